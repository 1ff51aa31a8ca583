"""pybullet for the whole package: import it from here (`from foldenv.bullet import pybullet as p`).

pybullet's C module prints "pybullet build time: ..." when first imported (pybullet 3.2.7
writes it to fd 2; builds differ), which would start every command's output, `foldenv
--help` included. Importing it once here with fds 1 and 2 silenced keeps the banner out;
later imports of pybullet anywhere get the loaded module, silently.
"""

from foldenv.assets import suppress_stdout

with suppress_stdout(stderr=True):
    import pybullet

__all__ = ["BulletClient", "pybullet"]


class BulletClient:
    """Owns one pybullet client (`self.client`, set by the subclass): closed by `close()` or `with`."""

    client: int | None = None

    def close(self) -> None:
        if self.client is not None and pybullet.isConnected(self.client):
            pybullet.disconnect(self.client)
        self.client = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

"""pybullet for the whole package: import it from here (`from foldenv.core.bullet import pybullet as p`).

pybullet's C module prints "pybullet build time: ..." when first imported (pybullet 3.2.7
writes it to fd 2; builds differ), which would start every command's output, `foldenv
--help` included. Importing it once here with fds 1 and 2 silenced keeps the banner out;
later imports of pybullet anywhere get the loaded module, silently.
"""

from foldenv.core.assets import suppress_stdout

with suppress_stdout(stderr=True):
    import pybullet

__all__ = ["BulletClient", "body_names", "pybullet"]


def body_names(body: int, client: int) -> tuple[dict[str, int], dict[str, int]]:
    """A loaded body's link and joint indices by name: (links, with the base at -1; joints)."""
    links = {pybullet.getBodyInfo(body, physicsClientId=client)[0].decode(): -1}
    joints = {}
    for j in range(pybullet.getNumJoints(body, physicsClientId=client)):
        info = pybullet.getJointInfo(body, j, physicsClientId=client)
        links[info[12].decode()] = j
        joints[info[1].decode()] = j
    return links, joints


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

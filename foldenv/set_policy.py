"""Old import path of the candidate-set network, now `foldenv.learning.set_policy`.

Stable-Baselines3 zips saved before the data-only format pickle their policy class by this
path (`foldenv.set_policy.SetPolicy`): `foldenv convert-model` needs it to read a trusted one.
"""

from foldenv.learning.set_policy import *  # noqa: F401,F403
from foldenv.learning.set_policy import SetPolicy, SetScorer  # noqa: F401

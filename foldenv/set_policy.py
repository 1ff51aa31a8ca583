"""Old import path of the candidate-set network, now `foldenv.learning.set_policy`.

Saved models pickle their policy class by this path (models/candidate_policy.zip names
`foldenv.set_policy.SetPolicy`), so it stays importable.
"""

from foldenv.learning.set_policy import *  # noqa: F401,F403
from foldenv.learning.set_policy import SetPolicy, SetScorer  # noqa: F401

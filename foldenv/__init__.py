"""foldenv: multi-step planning for a PR2 folding a chair."""

# Registration only names the entry point: `import foldenv` stays cheap (no pybullet,
# no pinocchio) and `gymnasium.make("foldenv/FoldChair-v0")` imports the env on demand.
from gymnasium.envs.registration import register as _register

_register(
    id="foldenv/FoldChair-v0",
    entry_point="foldenv.envs.fold_chair:FoldChairEnv",
    max_episode_steps=60,
    kwargs={"tasks": "fold_chair"},
)
_register(
    id="foldenv/FoldCandidates-v0",
    entry_point="foldenv.envs.fold_candidates:FoldCandidatesEnv",
    max_episode_steps=40,
    kwargs={"tasks": "fold_chair"},
)

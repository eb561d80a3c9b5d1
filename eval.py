"""Evaluate an experiment: ``python eval.py experiment=NAME [checkpoint=PATH] [key=value ...]``.

Without ``checkpoint=`` the published checkpoint ``checkpoints/NAME/`` is evaluated.
"""

import hydra
from omegaconf import DictConfig

from irobotics.config import register_resolvers
from irobotics.schemas import register_all

register_all()
register_resolvers()


@hydra.main(version_base="1.3", config_path="configs", config_name="eval")
def main(cfg: DictConfig) -> None:
    from irobotics.cli import main as run

    run(cfg, mode="eval")


if __name__ == "__main__":
    main()

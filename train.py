"""Train an experiment: ``python train.py experiment=NAME [key=value ...]`` (``--help`` lists the groups)."""

import hydra
from omegaconf import DictConfig

from irobotics.config import register_resolvers
from irobotics.schemas import register_all

register_all()
register_resolvers()


@hydra.main(version_base="1.3", config_path="configs", config_name="train")
def main(cfg: DictConfig) -> None:
    from irobotics.cli import main as run

    run(cfg, mode="train")


if __name__ == "__main__":
    main()

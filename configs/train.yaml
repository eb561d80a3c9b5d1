# Root config of train.py. Pick an experiment: python train.py experiment=homeostatic_ddqn
defaults:
  - run_schema
  - env: homeostatic
  - agent: ddqn
  - dataset: null
  - logger: tensorboard
  - experiment: homeostatic_ddqn
  - override hydra/help: irobotics
  - _self_

hydra:
  run:
    dir: ${run_dir:${resume},${paths.run_root}/${experiment}/${now:%Y-%m-%d_%H-%M-%S.%f}_${run_tag:}}
  sweep:
    dir: ${paths.run_root}/${experiment}/multirun_${now:%Y-%m-%d_%H-%M-%S.%f}_${run_tag:}
    subdir: ${hydra.job.num}_seed${seed}
  job:
    chdir: false

# Root config of eval.py: python eval.py experiment=homeostatic_ddqn [checkpoint=PATH]
defaults:
  - run_schema
  - env: homeostatic
  - agent: ddqn
  - dataset: null
  - logger: none
  - experiment: homeostatic_ddqn
  - override hydra/help: irobotics
  - _self_

hydra:
  run:
    dir: ${paths.run_root}/${experiment}/eval_${now:%Y-%m-%d_%H-%M-%S.%f}_${run_tag:}
  sweep:
    dir: ${paths.run_root}/${experiment}/multirun_eval_${now:%Y-%m-%d_%H-%M-%S.%f}_${run_tag:}
    subdir: ${hydra.job.num}_seed${seed}
  job:
    chdir: false

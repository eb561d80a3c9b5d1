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
    dir: ${run_dir:null,${paths.run_root}/${experiment}/multirun_${now:%Y-%m-%d_%H-%M-%S.%f}_${run_tag:}}
    subdir: ${sweep_subdir:${hydra.job.num},${hydra.overrides.task},${hydra.sweep.dir},${hydra.job.override_dirname}}
  job:
    chdir: false
    config:
      override_dirname:  # a sweep point's folder is named by its own settings, not by the run plumbing
        exclude_keys: [experiment, paths.run_root, paths.checkpoints, progress, num_threads, device, resume, checkpoint, logger.enabled]
  callbacks:
    output_check:  # the run (or sweep) folder must be writable: one line naming it otherwise
      _target_: irobotics.cli.OutputCheck
    sweep_report:  # a failing point does not stop the others; the failed ones are listed at the end (exit 1)
      _target_: irobotics.cli.SweepReport

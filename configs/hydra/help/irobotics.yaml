app_name: irobotics
header: |
  ${hydra.help.app_name}: train and evaluate the systems of iRobotics vol. 2 no. 3 (2019).

  python train.py experiment=NAME [group=option] [key=value ...]
  python eval.py  experiment=NAME [checkpoint=PATH] [key=value ...]
  python train.py -m seed=0,1,2 hydra/launcher=joblib        (local sweep)
footer: |
  Show the composed config: add --cfg job. Resume a killed run: resume=runs/NAME/DATE_TIME.
template: |
  ${hydra.help.header}
  == Configuration groups ==
  Compose your configuration from these groups (group=option); experiment/ selects the others.

  $APP_CONFIG_GROUPS

  == Config ==
  Override anything in the config (foo.bar=value)

  $CONFIG

  ${hydra.help.footer}

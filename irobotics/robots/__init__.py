"""Robot models as data and math, usable without an environment: ``ra605`` (the HIWIN arm), ``omni`` (the
three-wheeled omni-directional base)."""

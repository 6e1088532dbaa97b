# The paper's DAC (paper/_dac.yaml gains) on the cylinder of _cylinder.yaml.
extends: [../paper/_dac.yaml, _cylinder.yaml]
name: cylinder_dac

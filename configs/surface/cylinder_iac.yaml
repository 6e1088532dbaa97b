# The paper's IAC (paper/_iac.yaml gains) on the cylinder of _cylinder.yaml.
extends: [../paper/_iac.yaml, _cylinder.yaml]
name: cylinder_iac

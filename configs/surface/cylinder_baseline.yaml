# Exact-model inverse dynamics (the paper/baseline_1ms.yaml gains) on the cylinder of
# _cylinder.yaml: what the adaptive laws are compared with.
extends: [../paper/baseline_1ms.yaml, _cylinder.yaml]
name: cylinder_baseline

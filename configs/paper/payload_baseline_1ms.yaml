# Exact-model inverse dynamics that believes the bare arm while the plant carries 2 kg.
extends: baseline_1ms.yaml
name: payload_baseline_1ms
robot:
  payload: {mass: 2.0, offset: [0.0, 0.0, 0.0]}

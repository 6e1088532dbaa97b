# DAC, tuned by the tuned comparison's protocol A (seed 1, the best of seeds 0-2; J = 0.293784;
# docs/studies.md). From its best.yaml: Best trial 181 of a tune of paper/dac_1ms: objective 0.293784; controller.alpha0 = 0.0199174, loops.position.omega = 1692.66, loops.position.zeta = 1.08346, loops.force.omega = 91.8236.
extends: ../../paper/dac_1ms.yaml
name: tuned_dac
controller:
  kind: dac
  K1: [3667.8615404145494, 3667.8615404145494]
  Lambda: 781.1328790774977
  alpha0: 0.019917386965395422
  alpha1: 0.0
  beta: 1.0
  adaptation_rule: forward
impedance:
  M_d: [1.1860189968768389, 1.1860189968768389]
  K_d: [250.0, 250.0]
  B_d: critical

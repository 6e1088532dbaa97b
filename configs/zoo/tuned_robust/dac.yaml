# DAC, tuned by the tuned comparison's protocol B (seed 2, the best of seeds 0-2; J = 1.431;
# docs/studies.md). From its best.yaml: Best trial 11 of a tune of paper/dac_1ms: objective 1.431; controller.alpha0 = 0.000864442, loops.position.omega = 351.531, loops.position.zeta = 2.10163, loops.force.omega = 21.9507.
extends: ../../paper/dac_1ms.yaml
name: tuned_robust_dac
controller:
  kind: dac
  K1: [1477.5764262597795, 1477.5764262597795]
  Lambda: 83.63301738754764
  alpha0: 0.0008644424345425663
  alpha1: 0.0
  beta: 1.0
  adaptation_rule: forward
impedance:
  M_d: [20.754012386150723, 20.754012386150723]
  K_d: [250.0, 250.0]
  B_d: critical

# DAC, tuned by the tuned comparison's protocol A (seed 2, the best of seeds 0-2; J = 1.05948;
# docs/studies.md). From its best.yaml: Best trial 4 of a tune of paper/dac_1ms: objective 1.05948; controller.alpha0 = 0.00578499, loops.position.omega = 1056.24, loops.position.zeta = 0.737917, loops.force.omega = 23.0165.
extends: ../../paper/dac_1ms.yaml
name: tuned_dac
controller:
  kind: dac
  K1: [1558.8293909774222, 1558.8293909774222]
  Lambda: 715.6877710776606
  alpha0: 0.005784986470288631
  alpha1: 0.0
  beta: 1.0
  adaptation_rule: forward
impedance:
  M_d: [18.87647056895483, 18.87647056895483]
  K_d: [250.0, 250.0]
  B_d: critical

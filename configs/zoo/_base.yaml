# The classic force and impedance controllers on the paper's task (T_s = 1 ms), tuned by one
# rule for all, not per controller to win:
# - position loops along the tangent: critically damped at w_p = 30 rad/s (the exact-model
#   baseline's K_P = 900 1/s^2, K_D = 60 1/s); where a law outputs forces, K = L w_p^2 and
#   D = 2 L w_p with the task-space inertia L(q0) = diag(16.66, 3.787) kg;
# - every loop that regulates the normal force: dominant pole at the outer loop's
#   w_n = sqrt(K_d/M_d) = 10 rad/s on the nominal wall K0 = 10^4 N/m (eq. 24's base), computed
#   in each file.
extends: ../paper/_base.yaml
simulation: {dt: 0.001}

| reconstruction | F fitted to DAC 1 ms [N] | DAC 1 ms (Table 1 56.11) | IAC 1 ms (Table 1 45.61) | DAC 2 ms (Table 1 27.65) | IAC 2 ms (Table 1 22.71) | IAC/DAC 1 ms; 2 ms |
|---|---|---|---|---|---|---|
| ours | 56.7334 | 56.15 (×1.00) | 56.12 (×1.23) | 28.02 (×1.01) | 28.00 (×1.23) | 0.999; 0.999 |
| `controller.integral_rule × controller.lambda2` = trapezoid & 5 | 56.7334 | 56.15 (×1.00) | 45.39 (×1.00) | 28.02 (×1.01) | 22.66 (×1.00) | 0.808; 0.809 |

An explanation counts only if, at both T_s = 1 ms and 2 ms:
1. IAC/DAC SSE(f_e) is within ±0.05 of Table 1's (45.61/56.11 = 0.813, 22.71/27.65 = 0.821);
2. SSE(y) of each controller stays within ×1.3 of ours (no force bought with position);
3. SSE(f_e) keeps its 1/T_s scaling: 1 ms / 2 ms within 1.8–2.2 for each controller (Table 1: 2.03 DAC, 2.01 IAC).

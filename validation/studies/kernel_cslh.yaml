title: "Kernel x CSLH for FORM 0 and 1, Taylor bar, 100 us, against sphrun's FEM at 100 us"
description: |
  decks/taylor_bar.yaml shortened to ENDTIM 100 us (the bar has left the wall: the FEM contact lasts
  about 43 us), SPHKERN 0 (cubic spline), 1 (quintic), 2 (quadratic), 3 (quartic), 12 (Wendland C2)
  x CSLH 1.1, 1.2, 1.3, 1.5 x FORM 0, 1: 40 variants. The reference is decks/taylor_bar_fem.yaml run
  by the same sweep to the same 100 us (`--ref` given as a deck). Local cluster of 2 worker
  processes, 1 Numba thread each.
command: |
  nice -n 10 sphrun sweep decks/taylor_bar.yaml --vary CONTROL_SPH.FORM=0,1 --vary SECTION_SPH.SPHKERN=0,1,2,3,12 --vary SECTION_SPH.CSLH=1.1,1.2,1.3,1.5 --endtim 1e-4 --ref decks/taylor_bar_fem.yaml -o validation/runs/kernel_cslh --workers 2 --dashboard-address 127.0.0.1:0
  cp validation/runs/kernel_cslh/sweep.md validation/studies/kernel_cslh.md
discussion: |
  Wall time 1157.7 s for the 41 runs (40 variants and the FEM reference); the 40 variants' own wall
  times (run.json wall_s; the sweep's timing counts the variants only) add up to 2258.5 s, 2274.6 s
  with the FEM reference's 16.1 s: 1.96x from two worker processes on two cores (the machine was
  shared: the Table-2 sweep ran beside it for its first 17 minutes). Every variant finished. At 100 us
  the renormalised FORM 1 is much closer to the FEM than FORM 0 for every kernel: median over the 20
  variants of the summed |errors| of the four quantities 12.3 % for FORM 1 against 45.8 % for FORM 0;
  FORM 0 has head UX_max 15.0 to 22.8 % below the FEM and tail UX_max 9.5 to 24.3 % above it, where
  FORM 1 stays within +0.3 to +5.2 % (head) and -2.9 to -2.7 % (tail) for every kernel and CSLH. The
  best rows are FORM 1 with the quadratic (SPHKERN 2) or quartic (3) kernel at CSLH 1.3 (summed
  |errors| 4.8 and 5.1 %; FORM 1 with the deck's cubic spline and CSLH 1.2: 11.7 %). head_vx_max is the largest x-velocity of one
  particle (the head history point) and is noisy: a single rebounding particle gives +50 to +190 %
  in a few rows (FORM 0 at CSLH 1.1, FORM 1 with SPHKERN 1-3 at CSLH 1.5), which the other three
  quantities do not show; read those rows with that in mind. The sweep varies CSLH at a fixed 1 mm
  pitch only; the ranking is of this 100 us window, not of the 3 ms paper case.

  Calibration of the paper case at the same 100 us against the same FEM run (the reference folder
  of this sweep): FORM over 0, 1, 2, 3, 5, 6, SPHKERN over 0, 1, 3, 12 (discrete) and CSLH in
  [1.05, 1.5] (continuous), J = sum of the four |errors| in %:

      nice -n 10 sphrun calibrate decks/taylor_bar.yaml --ref validation/runs/kernel_cslh/reference --endtim 1e-4 --vary CONTROL_SPH.FORM=0,1,2,3,5,6 --vary SECTION_SPH.SPHKERN=0,1,3,12 --vary SECTION_SPH.CSLH=1.05:1.5 --objective head_ux_max,head_vx_max,tail_ux_max,tail_vx_max --rounds 3 --population 9 --seed 0 -o validation/runs/calibrate --workers 2 --dashboard-address 127.0.0.1:0

  3 rounds of 9 (26 runs, one met twice), 1160.7 s. Best: FORM 1, SPHKERN 1 (quintic), CSLH 1.13438,
  J = 4.77 % (head UX +0.32, head VX -1.12, tail UX -2.89, tail VX +0.43 %); then FORM 1 quartic CSLH
  1.327 (5.99 %) and FORM 3 quartic CSLH 1.200 (6.47 %); the best FORM 0/2/5 variants score 44 % and
  more. Ranking: [studies/calibrate_paper_100us.md](studies/calibrate_paper_100us.md); convergence:
  ![calibrate convergence](figures/calibrate_paper_100us_convergence.png). Three rounds are a short
  search (DE stopped at its round limit, not by convergence), and a 100 us window: this is not a
  calibration of the 3 ms paper case.

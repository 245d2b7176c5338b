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

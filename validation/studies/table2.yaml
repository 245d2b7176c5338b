title: "Paper Table 2 as one sweep: SPH FORM 0-6 against sphrun's FEM, Taylor bar, 3 ms"
description: |
  decks/taylor_bar.yaml (4000 particles, 3 ms) with CONTROL_SPH FORM varied over 0, 1, 2, 3, 5, 6
  (FORM 4 is refused by sphrun, docs/formulations.md), errors against the stored FEM reference
  taylor_bar_forms_fem (decks/taylor_bar_fem.yaml at 3 ms, stored by `sphrun validate --store`).
  Run on this shared 2-core machine: a local cluster of 2 worker processes, 1 Numba thread each,
  under `nice -n 10`. The same six runs as the case "Taylor bar ... FORMs" above (there with 2
  Numba threads each, one after the other).
command: |
  nice -n 10 sphrun sweep decks/taylor_bar.yaml --vary CONTROL_SPH.FORM=0,1,2,3,5,6 --ref taylor_bar_forms_fem --quantity head_ux_max --quantity head_vx_max --quantity tail_ux_max --quantity tail_vx_max --quantity final_length --quantity face_diameter -o validation/runs/table2 --workers 2 --dashboard-address 127.0.0.1:0
  cp validation/runs/table2/sweep.md validation/studies/table2.md
discussion: |
  Ran in full (3 ms), on this shared 2-core machine under heavy load (load average 9-12 from other
  engineers' work; this branch's test suite ran beside it for 17 of its 48 minutes and the kernel x
  CSLH sweep, two more worker processes, for the last 17): the sweep took 2891.8 s of wall
  time, against 4764.2 s for the sum of the six runs' own wall times (run.json wall_s), i.e. 1.65x
  from two worker processes on two cores. Every metric of every variant (17 each) is bit-identical
  to the stored references taylor_bar_forms_form{0,1,2,3,5,6} (`sphrun validate --store`, run one
  after the other with 2 Numba threads each): results do not depend on the thread count or on being
  run as a Dask task. The reading of the table is the one of the FORMs case above.

$ written by sphrun
*KEYWORD
*TITLE
Taylor bar, 1018 steel, 200 m/s, SPH 4000 particles (Nastasescu & Gavrila 2011)
*INCLUDE
materials/steel_1018.k
*CONTROL_UNITS
$#  length      time      mass      temp
        mm       sec  mtrc_ton         k
*CONTROL_TERMINATION
$#  endtim    endcyc     dtmin    endeng    endmas     nosol
     0.003         0       0.0       0.0     1.0e8         0
*CONTROL_TIMESTEP
$#  dtinit    tssfac      isdo    tslimt     dt2ms      lctm     erode     ms1st
       0.0       0.9         0       0.0       0.0         0         0         0
*CONTROL_SPH
$#    ncbs     boxid        dt      idim   nmneigh      form     start      maxv
         1         0     1e+20         3       150         0       0.0    1.0e15
*CONTROL_BULK_VISCOSITY
$#      q1        q2      type     btype    tstype
       1.5      0.06         1         0         0
*SECTION_SPH
$#   secid      cslh      hmin      hmax    sphini     death     start   sphkern
         1       1.2       0.2       2.0       0.0     1e+20       0.0         0
*PART
$#heading
bar
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         1         1         1         0         0         0                   0
*SPHRUN_SPH_CYLINDER
$#     pid        xo        yo        zo        ax        ay        az
         1       0.0       0.0       0.0       1.0       0.0       0.0
$#       r         l     pitch      nid1
       5.0      50.0       1.0         0
*INITIAL_VELOCITY_GENERATION
$#      id      styp     omega        vx        vy        vz     ivatn      icid
         1         2       0.0 -200000.0       0.0       0.0         0
$#      xc        yc        zc        nx        ny        nz     phase    irigid
       0.0       0.0       0.0       0.0       0.0       0.0         0         0
*RIGIDWALL_PLANAR_ID
$#      id                                                                 title
         1rigid wall x = 0
$#    nsid    nsidex     boxid    offset     birth     death     rwksf
         0         0         0       0.0       0.0     1e+20       1.0
$#      xt        yt        zt        xh        yh        zh      fric      wvel
       0.0       0.0       0.0       1.0       0.0       0.0       0.0       0.0
*SPHRUN_HISTORY_POINT
$#    name         x         y         z
head             0.0       0.0       0.0
tail            50.0       0.0       0.0
*DATABASE_GLSTAT
$#      dt    binary      lcur     ioopt
     1e-06         0         0         1
*DATABASE_MATSUM
$#      dt    binary      lcur     ioopt
     1e-06         0         0         1
*DATABASE_RWFORC
$#      dt    binary      lcur     ioopt
     1e-06         0         0         1
*DATABASE_NODOUT
$#      dt    binary      lcur     ioopt   option1   option2
     1e-06         0         0         1       0.0         0
*DATABASE_BINARY_D3PLOT
$#      dt      lcdt      beam     npltc    psetid
     2e-05                   0
*END

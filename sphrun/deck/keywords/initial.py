"""Initial velocities. Layouts: LS-DYNA keyword reference §8."""

from ..schema import REGISTRY, F, I, Keyword, When, card

G = "initial"

REGISTRY.add(Keyword("INITIAL_VELOCITY", (
    card(I("NSID", 0, "node set (0 = all nodes)"), I("NSIDEX", 0, "node set exempted"),
         I("BOXID", 0, "only nodes in this box"), I("IRIGID", 0, "rigid-body option (no effect)"),
         I("ICID", 0, "local coordinate system (not supported if > 0)"), label="card 1"),
    card(F("VX", 0.0, "x velocity"), F("VY", 0.0, "y velocity"), F("VZ", 0.0, "z velocity"),
         F("VXR", 0.0, "x angular velocity"), F("VYR", 0.0, "y angular velocity"),
         F("VZR", 0.0, "z angular velocity"), label="card 2"),
    card(F("VXE", 0.0, "x velocity of exempted nodes"), F("VYE", 0.0, "y velocity of exempted nodes"),
         F("VZE", 0.0, "z velocity of exempted nodes"), F("VXRE", 0.0, "angular x, exempted"),
         F("VYRE", 0.0, "angular y, exempted"), F("VZRE", 0.0, "angular z, exempted"),
         label="card 3 (NSIDEX > 0)", when=When("NSIDEX", ">", 0)),
), "Initial translational velocity of a node set.", G))

REGISTRY.add(Keyword("INITIAL_VELOCITY_GENERATION", (
    card(I("ID", 0, "part set, part or node set id (0 = all nodes)"),
         I("STYP", 1, "1 part set, 2 part, 3 node set", choices=(1, 2, 3)),
         F("OMEGA", 0.0, "angular velocity about the axis"), F("VX", 0.0, "x velocity"),
         F("VY", 0.0, "y velocity"), F("VZ", 0.0, "z velocity"),
         I("IVATN", 0, "slaved nodes option (no effect)"), I("ICID", None, "local system (not supported)"),
         label="card 1"),
    card(F("XC", 0.0, "x of a point on the rotation axis"), F("YC", 0.0, "y of the point"),
         F("ZC", 0.0, "z of the point"), F("NX", 0.0, "axis direction x"), F("NY", 0.0, "axis direction y"),
         F("NZ", 0.0, "axis direction z"), I("PHASE", 0, "0: applied at t = 0 on the undeformed geometry"),
         I("IRIGID", 0, "rigid-body option (no effect)"), label="card 2"),
), "Initial velocity v = (VX, VY, VZ) + OMEGA n x (x - xc) of a part, part set or node set.", G,
    repeat=True))

# *INITIAL_VELOCITY_NODE is not in the shared keyword reference; layout of the LS-DYNA Keyword Manual
# (R16 Vol I): one card per node, NID (I10), VX VY VZ VXR VYR VZR (F10), ICID (I10).
REGISTRY.add(Keyword("INITIAL_VELOCITY_NODE", (),
                     "Initial velocity of individual nodes (SPH particles or element nodes), one card per node. "
                     "Applied after *INITIAL_VELOCITY and *INITIAL_VELOCITY_GENERATION, so a listed node keeps "
                     "its own velocity.", G,
                     rows=card(I("NID", None, "node id (an SPH particle or an element node)", required=True, gt=0),
                               F("VX", 0.0, "x velocity"), F("VY", 0.0, "y velocity"), F("VZ", 0.0, "z velocity"),
                               F("VXR", 0.0, "x angular velocity (no effect: SPH and solid nodes have no "
                                             "rotational dofs)"),
                               F("VYR", 0.0, "y angular velocity (no effect)"),
                               F("VZR", 0.0, "z angular velocity (no effect)"),
                               I("ICID", 0, "local coordinate system (not supported if > 0)"), label="node card"),
                     row_id_field="NID"))

# WorldBase: the four-tier class hierarchy of the paper (generic object -> shape classes ->
# common objects -> specific objects). A class inherits every attribute it does not give from
# its parent and overrides those it gives. Points are in the object frame (origin at the
# object's centre, x along its yaw, z up): `extent` in half-dimensions plus `offset` in metres.
# Grasp width: a number (metres), `measured` (the object's narrower horizontal extent), or left
# out (open the gripper wide and close on force). See docs/knowledge-base.md.
format: plan-world/1
classes:
  # --- tier 1: the generic object, all the planner knows of an unidentified blob -----------
  object:
    tier: generic
    shape: unknown
    approach: { extent: [0, 0, 1], offset: [0, 0, 0.08] }    # above its top
    grasp_points:
      - { name: centre, extent: [0, 0, 0.4] }                 # no width: close on force
    constraints: []

  # --- tier 2: shape classes ----------------------------------------------------------------
  cylindrical:
    tier: shape
    parent: object
    shape: cylindrical
    grasp_points:
      - { name: body, extent: [0, 0, 0.2], width: measured }
  flat:
    tier: shape
    parent: object
    shape: flat
    grasp_points:
      - { name: middle, extent: [0, 0, 0], width: measured }
  spherical:
    tier: shape
    parent: object
    shape: spherical
    grasp_points:
      - { name: equator, extent: [0, 0, 0], width: measured }
  box-like:
    tier: shape
    parent: object
    shape: box
    grasp_points:
      - { name: middle, extent: [0, 0, 0.2], width: measured }

  # --- tier 3: common everyday objects ------------------------------------------------------
  cup:
    tier: common
    parent: cylindrical
    dimensions: [0.08, 0.08, 0.10]
    weight: 0.25
    # A cup is picked up by its handle, at the +x end of its box, from the side.
    approach: { extent: [1, 0, 0.2], offset: [0.08, 0, 0] }
    grasp_points:
      - { name: handle, extent: [1, 0, 0.2], offset: [-0.01, 0, 0], width: 0.015 }
    constraints: [upright, slow]                              # keep it from spilling
  can:
    tier: common
    parent: cylindrical
    dimensions: [0.066, 0.066, 0.12]
    weight: 0.35
    constraints: [upright]
  bottle:
    tier: common
    parent: cylindrical
    dimensions: [0.07, 0.07, 0.25]
    weight: 0.6
    grasp_points:
      - { name: neck, extent: [0, 0, 0.5], width: 0.03 }
    constraints: [upright]
  straw:
    tier: common
    parent: cylindrical
    dimensions: [0.006, 0.006, 0.20]
    weight: 0.002
    grasp_points:
      - { name: top, extent: [0, 0, 0.6], width: 0.004 }
  book:
    tier: common
    parent: flat
    dimensions: [0.18, 0.12, 0.03]
    weight: 0.4
  plate:
    tier: common
    parent: flat
    dimensions: [0.24, 0.24, 0.02]
    weight: 0.5
    grasp_points:
      - { name: rim, extent: [1, 0, 0], offset: [-0.01, 0, 0], width: 0.01 }
    constraints: [level]
  spoon:
    tier: common
    parent: flat
    dimensions: [0.16, 0.035, 0.015]
    weight: 0.03
    grasp_points:
      - { name: handle, extent: [-0.6, 0, 0], width: 0.01 }
  box:
    tier: common
    parent: box-like
  appliance:
    # The paper's awkward appliance: it must be picked up from one point, reached along a
    # path that a plain approach point cannot describe, so its plan fragment fills pick's
    # `approach` subaction.
    tier: common
    parent: box-like
    dimensions: [0.22, 0.14, 0.16]
    weight: 1.2
    grasp_points:
      - { name: grip, extent: [0, 0.6, 0.5], width: 0.03 }
    constraints: [upright]
    plan_fragments:
      approach:
        - { primitive: move-to, extent: [0, 1, 1], offset: [0, 0.12, 0.10] }
        - { primitive: move-to, extent: [0, 1, 0.5], offset: [0, 0.06, 0] }
        - { primitive: open-gripper, width: 0.06 }
        - { primitive: move-to, extent: [0, 0.6, 0.5], offset: [0, 0.03, 0] }

  # --- tier 4: specific objects of this user's domain -----------------------------------------
  my-cup:
    tier: specific
    parent: cup
    dimensions: [0.09, 0.085, 0.11]
    weight: 0.3

# PlanBase: STRIPS-like action templates (slots, preconditions, add and delete effects, default
# constraints, subactions) down to the arm primitives move-to, open-gripper, close-gripper and
# transport (a move with constraints, holding the object). Parameters of a primitive name a
# value source, e.g. `target: grasp-point(thing)`, filled from the objects; see
# docs/knowledge-base.md.
format: plan-actions/1
constraints:
  upright: { meaning: "keep the object's orientation (no spilling)", contradicts: [tilt] }
  tilt: { meaning: "turn the object about a horizontal axis", contradicts: [upright, level] }
  level: { meaning: "keep the object's top face horizontal", contradicts: [tilt] }
  slow: { meaning: "move at reduced speed", contradicts: [fast] }
  fast: { meaning: "move at the arm's normal speed", contradicts: [slow] }
  clear-path: { meaning: "keep the carried object above the others" }
actions:
  # --- primitives -------------------------------------------------------------------------
  approach:
    slots: { thing: object }
    primitive: move-to
    params: { target: approach-point(thing) }
  open-hand:
    slots: { thing: object }
    primitive: open-gripper
    params: { width: open-width(thing) }
    defaults: { clearance: 0.02 }
  reach:
    slots: { thing: object }
    primitive: move-to
    params: { target: grasp-point(thing) }
  close-hand:
    slots: { thing: object }
    primitive: close-gripper
    params: { width: grasp-width(thing), force: grasp-force }
    add: [holding(thing)]
    delete: [hand-empty]
  lift:
    slots: { thing: object }
    primitive: transport
    params: { target: lift(thing) }
    object_constraints: true
    constraints: [fast]
    defaults: { lift: 0.10 }
  transport:
    slots: { thing: object, destination: location }
    preconditions: [holding(thing)]
    primitive: transport
    params: { target: above(destination) }
    object_constraints: true
    constraints: [fast, clear-path]
    defaults: { clearance: 0.05 }
  lower:
    slots: { thing: object, destination: location }
    preconditions: [holding(thing)]
    primitive: transport
    params: { target: place(destination) }
    object_constraints: true
    constraints: [slow]
  lower-into:
    slots: { thing: object, container: object }
    preconditions: [holding(thing)]
    primitive: transport
    params: { target: into(container) }
    object_constraints: true
    constraints: [slow]
  pour-out:
    # Pouring must tilt the object, lifting the upright constraint the object carries.
    slots: { thing: object, container: object }
    preconditions: [holding(thing)]
    primitive: transport
    params: { target: above(container), tilt: tilt }
    object_constraints: true
    constraints: [tilt, slow]
    overrides: [upright, level]
    defaults: { tilt: 1.9, clearance: 0.03 }
  release:
    slots: { thing: object }
    preconditions: [holding(thing)]
    primitive: open-gripper
    params: { width: release-width(thing) }
    add: [hand-empty]
    delete: [holding(thing)]
    defaults: { clearance: 0.02 }
  retreat:
    slots: { thing: object }
    primitive: move-to
    params: { target: retreat(thing) }
    defaults: { lift: 0.08 }
  # --- composite actions ------------------------------------------------------------------
  grasp:
    slots: { thing: object }
    preconditions: [hand-empty]
    subactions:
      - { action: open-hand, thing: thing }
      - { action: reach, thing: thing }
      - { action: close-hand, thing: thing }
  pick:
    words: [pick, take, lift]
    slots: { thing: object }
    preconditions: [hand-empty, clear(thing)]
    add: [held(thing)]
    delete: [on-table(thing)]
    subactions:
      - { action: approach, thing: thing }
      - { action: grasp, thing: thing }
      - { action: lift, thing: thing }
  place:
    slots: { thing: object, destination: location }
    preconditions: [holding(thing)]
    add: [on-table(thing), "at(thing, destination)"]
    delete: [held(thing)]
    subactions:
      - { action: transport, thing: thing, destination: destination }
      - { action: lower, thing: thing, destination: destination }
      - { action: release, thing: thing }
      - { action: retreat, thing: thing }
  put:
    words: [put, set]
    slots: { thing: object, destination: location }
    subactions:
      - { action: pick, thing: thing }
      - { action: place, thing: thing, destination: destination }
  put-in:
    slots: { thing: object, container: object }
    add: ["in(thing, container)"]
    delete: [held(thing)]
    subactions:
      - { action: pick, thing: thing }
      - { action: transport, thing: thing, destination: container }
      - { action: lower-into, thing: thing, container: container }
      - { action: release, thing: thing }
      - { action: retreat, thing: thing }
  move:
    words: [move, bring, carry]
    slots: { thing: object, destination: location }
    subactions:
      - { action: pick, thing: thing }
      - { action: place, thing: thing, destination: destination }
  pour:
    slots: { thing: object, container: object }
    add: [on-table(thing)]
    delete: [held(thing)]
    subactions:
      - { action: pick, thing: thing }
      - { action: transport, thing: thing, destination: container }
      - { action: pour-out, thing: thing, container: container }
      - { action: transport, thing: thing, destination: container }
      - { action: place-back, thing: thing }
      - { action: release, thing: thing }
      - { action: retreat, thing: thing }
  place-back:
    slots: { thing: object }
    preconditions: [holding(thing)]
    primitive: transport
    params: { target: origin(thing) }
    object_constraints: true
    constraints: [slow]
  give:
    words: [give, hand]
    slots: { thing: object }
    add: [given(thing)]
    delete: [held(thing)]
    subactions:
      - { action: pick, thing: thing }
      - { action: hand-over, thing: thing }
      - { action: release, thing: thing }
  hand-over:
    slots: { thing: object }
    preconditions: [holding(thing)]
    primitive: transport
    params: { target: user }
    object_constraints: true
    constraints: [slow]

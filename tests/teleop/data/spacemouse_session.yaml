# A recorded SpaceMouse session, one reading per control tick (Z-up axes, buttons [left, right]).
# Left = deadman, right = gripper toggle. `expect` is the action the tick must give
# (null: hold still), with the default mapping (identity axes, deadband 0.1, scale 1).
- {t: 0.0, y: 0.8, buttons: [0, 0], expect: null}             # pushing, deadman not held
- {t: 0.1, y: 0.8, buttons: [1, 0], expect: [0.0, 0.7777778, 0.0, -1.0]}
- {t: 0.2, x: -1.0, z: 0.05, buttons: [1, 0], expect: [-1.0, 0.0, 0.0, -1.0]}   # z in the deadband
- {t: 0.3, x: 0.04, y: -0.06, roll: 0.9, buttons: [1, 0], expect: [0.0, 0.0, 0.0, -1.0]}  # rotation ignored
- {t: 0.4, z: -0.55, buttons: [1, 1], expect: [0.0, 0.0, -0.5, 1.0]}   # gripper pressed: closes
- {t: 0.5, z: 1.0, buttons: [1, 1], expect: [0.0, 0.0, 1.0, 1.0]}      # still held: no second toggle
- {t: 0.6, z: 1.0, buttons: [1, 0], expect: [0.0, 0.0, 1.0, 1.0]}
- {t: 0.7, buttons: [1, 1], expect: [0.0, 0.0, 0.0, -1.0]}             # pressed again: opens
- {t: 0.8, x: 0.7, buttons: [0, 0], expect: null}                      # deadman released
- {t: 0.9, buttons: [0, 1], expect: null, done: true}                  # gripper without deadman: done

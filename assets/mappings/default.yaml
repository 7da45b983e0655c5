# forcelab gamepad and keyboard mapping (the built-in default; copy and edit to change it).
#
# Names are SDL's GameController names, the same as in SDL's community gamecontrollerdb.txt:
#   sticks    leftx lefty rightx righty      -1..1 (SDL: x +right, y +down), dead zone applied
#   triggers  lefttrigger righttrigger       0..1 (released = 0), trigger dead zone applied
#   buttons   a b x y back guide start leftstick rightstick leftshoulder rightshoulder
#             dpup dpdown dpleft dpright misc1 paddle1 paddle2 paddle3 paddle4 touchpad  (0 or 1)
# Task axes: x y z (translation) rx ry rz (rotation), task frame: +z points into the surface.
# A deflection on a position-controlled axis commands velocity (x max_speed / max_turn), on a
# force-controlled axis force (x max_force / max_torque), as in the paper. Every section given
# here replaces the built-in one; a section left out keeps the built-in default.

# Dead zone, as a fraction of full deflection: |raw| <= deadzone reads 0; beyond it the value is
# rescaled, (|raw| - deadzone) / (1 - deadzone), so it is continuous and still reaches +-1.
deadzone: 0.15
trigger_deadzone: 0.05

# Task axis <- one source, or a list of {source, scale} terms summed and clamped to [-1, 1].
# A leading '-' on a source name flips its sign (same as scale: -1).
axes:
  x: {source: lefty, scale: -1}      # left stick up: +x
  y: {source: leftx, scale: 1}       # left stick right: +y
  z:                                 # triggers suit force magnitude:
    - {source: righttrigger, scale: 1}   #   right trigger pushes (+z, into the surface)
    - {source: lefttrigger, scale: -1}   #   left trigger pulls (-z)
  rx: {source: righty, scale: -1}    # right stick up: +rx
  ry: {source: rightx, scale: 1}     # right stick right: +ry
  rz: [dpright, -dpleft]             # d-pad right/left: +rz / -rz (full deflection while held)

# Action <- a button or a list of buttons. Each press acts once.
buttons:
  next_strategy: rightshoulder
  previous_strategy: leftshoulder
  toggle_switching: y                # hybrid switching: unidirectional <-> bidirectional
  zero_sensor: back                  # re-zero the force sensor bias
  stop: [b, start]                   # safety stop: the arm holds

# The list next_strategy / previous_strategy cycle through (controller type names).
strategies: [integral, impact, impedance, pd_filtered]
# Buttons that select one strategy directly (added to the list above if not in it).
select_strategy: {a: integral, x: impact}

# The keyboard, used for the axes when no gamepad is connected (needs the app's window focused).
# Key actions work with or without a gamepad. Key names are SDL's (W, Up, PageUp, Escape, 1...).
keyboard:
  deflection: 1.0                    # a held key's deflection (0..1)
  axes:
    x: {plus: W, minus: S}
    y: {plus: D, minus: A}
    z: {plus: E, minus: Q}           # E pushes into the surface, Q pulls
    rx: {plus: Up, minus: Down}
    ry: {plus: Right, minus: Left}
    rz: {plus: PageUp, minus: PageDown}
  buttons:
    next_strategy: N
    previous_strategy: P
    toggle_switching: B
    zero_sensor: Z
    stop: [Escape, Space]
  select_strategy: {"1": integral, "2": impact, "3": impedance, "4": pd_filtered}

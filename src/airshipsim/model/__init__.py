"""The airship: parameters, frames, atmosphere, kino-dynamics, aerodynamics, propulsion, actuators."""

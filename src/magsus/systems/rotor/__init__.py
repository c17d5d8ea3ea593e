"""Rotor on attractive magnetic bearings (Hebbale & Taylor): magnetic-circuit electromagnet
(App. A), eddy-current lift and drag (App. B), 1/2/4-magnet models and their control."""

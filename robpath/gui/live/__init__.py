"""The live run in the window: the simulation controller and its parts, the stepper it drives, what it draws."""

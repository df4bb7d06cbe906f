"""airlint: lint and fix the motor-mixing tables of Paparazzi airframe files."""

__version__ = "0.1.0"

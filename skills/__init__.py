"""flexbt's built-in skills, one per module; each module lists its skills in ``SKILLS``."""

"""GPU-side helpers of the pipeline: texture uploads and program building (moderngl + PyOpenGL)."""

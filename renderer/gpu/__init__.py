"""Everything that touches GL: the one context factory (:mod:`.context`), the :class:`~.pipeline.Renderer`
(caches and the order of a frame), shader composition (:mod:`.shaderlib`) and programs (:mod:`.programs`),
texture uploads (:mod:`.textures`, :mod:`.threshold`, :mod:`.scene_textures`), what a draw binds
(:mod:`.bindings`), render targets (:mod:`.frame`), mesh parts (:mod:`.parts`) and the outline and paper
passes (:mod:`.edges`)."""

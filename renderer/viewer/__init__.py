"""The interactive viewer: the window and its events (:mod:`.window`, pyglet) and the GL-free state the
keys change (:mod:`.state`)."""

"""The render benchmark library: the accuracy-versus-time sweep (:mod:`.sweep`) and scaling, effect cost
and the peer row (:mod:`.costs`). The scripts that run them and their results are in ``bench/`` at the top."""

"""Measurements of rendered frames: tone curves (:mod:`.tonecurve`), atlas comparisons (:mod:`.compare`),
contact sheets (:mod:`.contact`), the float64 shading reference (:mod:`.reference`) and turntables with
their flicker figure (:mod:`.turntable`) and its motion-compensated form (:mod:`.crawl`); stroke scale
and seams (:mod:`.stroke_metrics`)."""

// The seed's layout: 5 tiles side by side (highlight/paper, lightest hatch, ..., darkest).
uniform sampler2D uStrip;

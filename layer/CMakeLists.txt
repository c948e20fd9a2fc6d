# (owned by the layer work; replaced by the foundation issue)

&a {k: *a}

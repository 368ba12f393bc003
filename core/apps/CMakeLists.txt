# Applications over the core library and the plugins' exported libraries. Each is a static
# library with a public include/throwkit_apps/ and declares its own links; the CLI (core/cli)
# and the tests link them.
add_subdirectory(experiments)
add_subdirectory(sequence)

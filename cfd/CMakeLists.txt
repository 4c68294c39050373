# cfd/ — the embedded Eulerian granular-flow solver (issues 3 and 4). Nothing is built
# here yet; see cfd/README.md.

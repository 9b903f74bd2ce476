//! OpenSim files: `.trc` markers, `.mot` / `.sto` motions and storages.

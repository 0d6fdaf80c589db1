#pragma once
// Checkpoint and restart: System::write_checkpoint / System::read_checkpoint (see system.hpp)
// store the complete state (bodies, spheres, neighbour lists, contact history, walls, meshes,
// time) in a binary file, so that a restarted run continues bit for bit.
#include "draftlab/dem/system.hpp"

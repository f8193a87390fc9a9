#pragma once
/// @file message_transport.hpp
/// @brief How Open MPI moves the halo's messages between ranks on one machine.
///
/// A step sends each halo copy's state (10 doubles) and gets its forces back (6 to 8 doubles):
/// tens of kilobytes a step, every few hundred microseconds. Above its eager limit (4 kB), Open
/// MPI's shared-memory transport copies such a message with one system call into the other
/// process (`process_vm_readv`, "CMA"), which costs more at this size than copying it twice
/// through the shared segment: on the full heated-plate case on two ranks, the positions'
/// message took 23 us a step with the system call and 13 us without (docs/performance.md,
/// "Balancing by measured costs"). So, before MPI starts, this asks for the copies, unless the
/// user chose otherwise (`OMPI_MCA_btl_vader_single_copy_mechanism` set in the environment, or
/// `mpirun --mca btl_vader_single_copy_mechanism cma`). Other MPI libraries ignore the variable.

#include <cstdlib>

namespace pulvis::dem {

inline void prefer_copied_messages() {
  ::setenv("OMPI_MCA_btl_vader_single_copy_mechanism", "none", /*overwrite=*/0);
}

} // namespace pulvis::dem

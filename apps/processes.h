// The processes of one dlap run: one, or the ranks of an MPI job (`mpirun -np P dlap ...`),
// among which dlap curvature shares its slabs (issue #20). Rank 0 reads nothing more than the
// others, writes the output and prints; the other ranks print nothing (their output goes to
// /dev/null) and send rank 0 their slabs' records, or their error.
#ifndef DLAP_APPS_PROCESSES_H
#define DLAP_APPS_PROCESSES_H

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace dlap::cli {

/// This process's rank and the number of processes.
struct Processes {
  int rank = 0;
  int size = 1;
  bool distributed() const { return size > 1; }
};
const Processes& processes();

/// Joins the MPI job when the process was started by mpirun (OpenMPI's or PMIx's environment
/// variables), in a build with MPI; otherwise the run is one process.
void start_processes(int* argc, char*** argv);

/// Ends the job's part in this process and returns `code` to exit with: a failure of rank 0
/// in a job of several ends every rank (MPI_Abort), since the others may wait for it.
int finish_processes(int code);

/// Sends rank 0 this rank's failure (exit code and message), which rank 0 reports as its own
/// when it next waits for this rank. Nothing on rank 0 or in one process.
void report_failure(int code, const std::string& message);

/// Seconds a rank waits for another (a slab, a broadcast) before the job fails, unless
/// DLAP_MPI_TIMEOUT says otherwise. A rank on the same host that is stopped or has ended is
/// noticed within a second, whatever the timeout.
constexpr double default_mpi_timeout_seconds = 3600;

/// Called by every rank right after parsing its command line (`parsed`: it parsed): checks that
/// every rank parsed the same arguments and sees the same input files (sizes, modification
/// times). Throws Input_error otherwise, on every rank, naming the first rank that differs.
/// Nothing in one process.
void agree_on_command(const std::vector<std::string>& args, const std::string& input, bool parsed);

/// `value` of rank 0, on every rank (every rank calls it at the same point).
int broadcast_from_rank_0(int value);
/// `text` of rank 0, on every rank (as the int one).
std::string broadcast_from_rank_0(const std::string& text);

/// Sends rank 0 a slab: a text (what rank 0 needs beside the records), then `bytes` of records
/// read by `read(buffer, bytes)` in pieces.
void send_slab(const std::string& text, std::uint64_t bytes, const std::function<void(char*, std::size_t)>& read);

/// On rank 0: the text of the next slab `source` sends. When `source` failed instead, throws its
/// error (Input_error for exit code 2, Resource_error for 3, Error otherwise) as "rank N: ...".
std::string receive_slab_text(int source);
/// On rank 0: a reader of the records that follow that text (Ply_slab_writer::append's source).
std::function<void(char*, std::size_t)> receive_slab_records(int source);

}  // namespace dlap::cli

#endif

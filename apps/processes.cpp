#include "processes.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "dlap/support/errors.h"

#if defined(DLAP_WITH_MPI)
#include <mpi.h>
#endif

namespace dlap::cli {
namespace {

Processes this_run;

#if defined(DLAP_WITH_MPI)
constexpr int text_tag = 1, records_tag = 2, failure_tag = 3;
constexpr std::size_t piece_bytes = std::size_t(4) << 20;
bool joined = false;

bool started_by_mpirun() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}

void send_bytes(const char* data, std::size_t bytes, int tag) {
  MPI_Send(data, int(bytes), MPI_BYTE, 0, tag, MPI_COMM_WORLD);
}

std::vector<char> receive_bytes(int source, int tag) {
  MPI_Status status;
  MPI_Probe(source, tag, MPI_COMM_WORLD, &status);
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::vector<char> data(std::size_t(std::max(count, 0)));
  MPI_Recv(data.data(), count, MPI_BYTE, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return data;
}
#endif

}  // namespace

const Processes& processes() { return this_run; }

void start_processes(int* argc, char*** argv) {
#if defined(DLAP_WITH_MPI)
  if (!started_by_mpirun()) return;
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) return;
  joined = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &this_run.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &this_run.size);
  if (this_run.rank != 0) {  // one voice: rank 0 prints the progress, the summary and every error
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) {}
  }
#else
  (void)argc, (void)argv;
#endif
}

int finish_processes(int code) {
#if defined(DLAP_WITH_MPI)
  if (!joined) return code;
  if (this_run.rank == 0 && code != 0 && this_run.distributed()) {
    std::fflush(stdout), std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, code);
  }
  MPI_Finalize();
#endif
  return code;
}

void report_failure(int code, const std::string& message) {
#if defined(DLAP_WITH_MPI)
  if (!joined || this_run.rank == 0) return;
  std::string text = std::to_string(code) + " " + message;
  send_bytes(text.data(), text.size(), failure_tag);
#else
  (void)code, (void)message;
#endif
}

int broadcast_from_rank_0(int value) {
#if defined(DLAP_WITH_MPI)
  if (joined && this_run.distributed()) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  return value;
}

std::string broadcast_from_rank_0(const std::string& text) {
  std::string value = text;
#if defined(DLAP_WITH_MPI)
  if (joined && this_run.distributed()) {
    unsigned long long size = value.size();
    MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    value.resize(std::size_t(size));
    for (std::size_t at = 0; at < value.size(); at += piece_bytes) {
      const int n = int(std::min<std::size_t>(piece_bytes, value.size() - at));
      MPI_Bcast(value.data() + at, n, MPI_CHAR, 0, MPI_COMM_WORLD);
    }
  }
#endif
  return value;
}

void send_slab(const std::string& text, std::uint64_t bytes, const std::function<void(char*, std::size_t)>& read) {
#if defined(DLAP_WITH_MPI)
  send_bytes(text.data(), text.size(), text_tag);
  std::vector<char> piece(piece_bytes);
  for (std::uint64_t left = bytes; left > 0;) {
    const std::size_t n = std::size_t(std::min<std::uint64_t>(left, piece_bytes));
    read(piece.data(), n);
    send_bytes(piece.data(), n, records_tag);
    left -= n;
  }
#else
  (void)text, (void)bytes, (void)read;
  throw Error("send_slab: this build has no MPI");
#endif
}

std::string receive_slab_text(int source) {
#if defined(DLAP_WITH_MPI)
  MPI_Status status;
  MPI_Probe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
  if (status.MPI_TAG == failure_tag) {
    const std::vector<char> data = receive_bytes(source, failure_tag);
    const std::string text(data.begin(), data.end());
    const std::size_t space = text.find(' ');
    const int code = std::atoi(text.substr(0, space).c_str());
    const std::string message = "rank " + std::to_string(source) + ": " + text.substr(space == std::string::npos ? 0 : space + 1);
    if (code == 2) throw Input_error(message);
    if (code == 3) throw Resource_error(message);
    throw Error(message);
  }
  const std::vector<char> data = receive_bytes(source, text_tag);
  return std::string(data.begin(), data.end());
#else
  (void)source;
  throw Error("receive_slab_text: this build has no MPI");
#endif
}

std::function<void(char*, std::size_t)> receive_slab_records(int source) {
#if defined(DLAP_WITH_MPI)
  auto pending = std::make_shared<std::vector<char>>();
  auto used = std::make_shared<std::size_t>(0);
  return [source, pending, used](char* buffer, std::size_t bytes) {
    for (std::size_t filled = 0; filled < bytes;) {
      if (*used == pending->size()) *pending = receive_bytes(source, records_tag), *used = 0;
      const std::size_t n = std::min(bytes - filled, pending->size() - *used);
      std::memcpy(buffer + filled, pending->data() + *used, n);
      filled += n, *used += n;
    }
  };
#else
  (void)source;
  throw Error("receive_slab_records: this build has no MPI");
#endif
}

}  // namespace dlap::cli

#include "processes.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <thread>
#include <vector>

#include <sys/stat.h>

#include "dlap/io/volume_io.h"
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
bool failure_undelivered = false;  // this rank's failure could not reach rank 0

bool started_by_mpirun() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}

/// Where each rank runs: its host (a hash of the name) and process id, for the liveness checks.
struct Rank_place {
  std::uint64_t host = 0;
  std::uint64_t pid = 0;
};
std::vector<Rank_place> places;

std::uint64_t fnv1a(const char* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 1099511628211ull;
  return h;
}

double timeout_seconds() {
  const char* text = std::getenv("DLAP_MPI_TIMEOUT");
  const double t = text ? std::atof(text) : 0.0;
  return t > 0 ? t : default_mpi_timeout_seconds;
}

/// Throws Resource_error when rank `peer` (every other rank for -1), on this host, is stopped
/// or gone: waiting for it would never end. Ranks on other hosts are covered by the timeout.
void check_alive(int peer) {
  for (int r = 0; r < int(places.size()); ++r) {
    if ((peer >= 0 && r != peer) || r == this_run.rank || places[r].host != places[this_run.rank].host) continue;
    std::ifstream stat("/proc/" + std::to_string(places[r].pid) + "/stat");
    std::string line;
    std::getline(stat, line);
    const std::size_t close = line.rfind(')');
    const char state = close != std::string::npos && close + 2 < line.size() ? line[close + 2] : 'X';
    if (state == 'T' || state == 't')
      throw Resource_error("rank " + std::to_string(r) + " (process " + std::to_string(places[r].pid) +
                           ") is stopped: the job cannot go on without it");
    if (state == 'Z' || state == 'X')
      throw Resource_error("rank " + std::to_string(r) + " (process " + std::to_string(places[r].pid) +
                           ") has ended before the job: the job cannot go on without it");
  }
}

/// Polls `done()` until it is true; meanwhile checks every second that `peer` runs, and gives
/// up after DLAP_MPI_TIMEOUT seconds without completion (Resource_error saying `what`).
template <class Done>
void wait_until(Done&& done, int peer, const std::string& what) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto next_check = start + std::chrono::seconds(1);
  for (auto pause = std::chrono::microseconds(1);; pause = std::min(pause * 2, std::chrono::microseconds(1000))) {
    if (done()) return;
    std::this_thread::sleep_for(pause);
    const auto now = clock::now();
    if (now < next_check) continue;
    check_alive(peer);
    next_check = now + std::chrono::seconds(1);
    const double waited = std::chrono::duration<double>(now - start).count();
    if (waited > timeout_seconds())
      throw Resource_error("waited " + std::to_string(int(waited)) + " s for " + what +
                           " (DLAP_MPI_TIMEOUT; a rank hung or is far slower than the others?)");
  }
}

void wait_for(MPI_Request& request, int peer, const std::string& what) {
  wait_until([&] {
    int done = 0;
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    return done != 0;
  }, peer, what);
}

MPI_Status probe(int source, int tag, const std::string& what) {
  MPI_Status status;
  wait_until([&] {
    int found = 0;
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &found, &status);
    return found != 0;
  }, source, what);
  return status;
}

void send_bytes(const char* data, std::size_t bytes, int tag) {
  MPI_Request request;
  MPI_Isend(data, int(bytes), MPI_BYTE, 0, tag, MPI_COMM_WORLD, &request);
  wait_for(request, 0, "rank 0 to receive this rank's slab");
}

std::vector<char> receive_bytes(int source, int tag) {
  const MPI_Status status = probe(source, tag, "rank " + std::to_string(source) + "'s slab");
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::vector<char> data(std::size_t(std::max(count, 0)));
  MPI_Recv(data.data(), count, MPI_BYTE, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return data;
}

void broadcast(void* data, int count, MPI_Datatype type) {
  MPI_Request request;
  MPI_Ibcast(data, count, type, 0, MPI_COMM_WORLD, &request);
  wait_for(request, this_run.rank == 0 ? -1 : 0, "a value every rank shares");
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
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const Rank_place mine{fnv1a(host, std::strlen(host)), std::uint64_t(::getpid())};
  places.resize(std::size_t(this_run.size));
  MPI_Allgather(&mine, 2, MPI_UINT64_T, places.data(), 2, MPI_UINT64_T, MPI_COMM_WORLD);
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
  if ((this_run.rank == 0 || failure_undelivered) && code != 0 && this_run.distributed()) {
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
  try {
    send_bytes(text.data(), text.size(), failure_tag);
  } catch (const Error&) {
    failure_undelivered = true;  // rank 0 is stopped or gone: finish_processes ends the job
  }
#else
  (void)code, (void)message;
#endif
}

void agree_on_command(const std::vector<std::string>& args, const std::string& input, bool parsed) {
#if defined(DLAP_WITH_MPI)
  if (!joined || !this_run.distributed()) return;
  std::uint64_t fingerprint = 0;
  for (const std::string& a : args) fingerprint = fnv1a(a.data(), a.size() + 1, fingerprint);
  // The input as each rank sees it: its files' sizes and modification times.
  if (!input.empty())
    for (const std::string& file : voxel_image_files(input)) {
      struct stat st {};
      const std::string seen = ::stat(file.c_str(), &st) == 0 ? std::to_string(st.st_size) + " " + std::to_string(st.st_mtime)
                                                               : std::string("missing");
      fingerprint = fnv1a(seen.data(), seen.size() + 1, fingerprint);
    }
  const std::uint64_t mine[2] = {parsed ? 1u : 0u, fingerprint};
  std::vector<std::uint64_t> all(2 * std::size_t(this_run.size));
  MPI_Request request;
  MPI_Iallgather(mine, 2, MPI_UINT64_T, all.data(), 2, MPI_UINT64_T, MPI_COMM_WORLD, &request);
  wait_for(request, -1, "every rank's command line");
  for (int r = 0; r < this_run.size; ++r) {
    if (all[2 * std::size_t(r)] == 0)
      throw Input_error("rank " + std::to_string(r) + ": its command line does not parse (every rank must run the same "
                        "command; run it as one process to see the error)");
    if (all[2 * std::size_t(r) + 1] != all[1])
      throw Input_error("rank " + std::to_string(r) + " was given another command line or sees other input files than "
                        "rank 0: every rank must run the same command on the same files");
  }
#else
  (void)args, (void)input, (void)parsed;
#endif
}

int broadcast_from_rank_0(int value) {
#if defined(DLAP_WITH_MPI)
  if (joined && this_run.distributed()) broadcast(&value, 1, MPI_INT);
#endif
  return value;
}

std::string broadcast_from_rank_0(const std::string& text) {
  std::string value = text;
#if defined(DLAP_WITH_MPI)
  if (joined && this_run.distributed()) {
    unsigned long long size = value.size();
    broadcast(&size, 1, MPI_UNSIGNED_LONG_LONG);
    value.resize(std::size_t(size));
    for (std::size_t at = 0; at < value.size(); at += piece_bytes) {
      const int n = int(std::min<std::size_t>(piece_bytes, value.size() - at));
      broadcast(value.data() + at, n, MPI_CHAR);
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
  const MPI_Status status = probe(source, MPI_ANY_TAG, "rank " + std::to_string(source) + "'s slab");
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

// MpiCampaign with MPI. Rank 0's main thread serves the other ranks (polling, so that it leaves
// the core to its workers) while its worker threads run; the others' workers take turns at MPI
// (MPI_THREAD_SERIALIZED) for one request and its reply. A request carries the record of the
// worker's last run, or its error; the reply is the next key, or nothing when none is left.
#include <mpi.h>

#include <fmt/format.h>

#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rmpc/campaign/mpi_campaign.h"
#include "rmpc/config/fnv1a.h"
#include "run_queue.h"

namespace rmpc::campaign {
namespace {

constexpr int kRequestTag = 1, kReplyTag = 2;
// What a request holds after its first byte.
constexpr char kNothing = 'N', kRecord = 'R', kError = 'E';
// Each probe runs the MPI library's progress engine, which costs the core rank 0's own worker
// runs on; a run takes tens of milliseconds, so a request waits a few percent of one at most.
constexpr auto kPollPeriod = std::chrono::milliseconds(2);

std::string encode_key(const RunKey& key) {
  const auto& [family, seed, controller] = key;
  return fmt::format("{}\n{}\n{}", family, seed, controller);  // names hold no newline
}

RunKey decode_key(const std::string& text) {
  const auto a = text.find('\n'), b = text.rfind('\n');
  if (a == std::string::npos || a == b) throw std::invalid_argument("a malformed run key");
  return {text.substr(0, a), std::stoll(text.substr(a + 1, b - a - 1)), text.substr(b + 1)};
}

void send(const std::string& bytes, int to, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

// The next message with `tag` from `from` (MPI_ANY_SOURCE: any), blocking; its source.
std::string receive(int from, int tag, int* source) {
  MPI_Status status;
  MPI_Probe(from, tag, MPI_COMM_WORLD, &status);
  int n = 0;
  MPI_Get_count(&status, MPI_BYTE, &n);
  std::string bytes(static_cast<std::size_t>(n), '\0');
  MPI_Recv(bytes.data(), n, MPI_BYTE, status.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (source != nullptr) *source = status.MPI_SOURCE;
  return bytes;
}

// Rank 0's main thread: answers the other ranks' `workers` worker threads until each was told
// that nothing is left.
void serve(RunQueue& queue, int workers) {
  for (int active = workers; active > 0;) {
    int pending = 0;
    MPI_Iprobe(MPI_ANY_SOURCE, kRequestTag, MPI_COMM_WORLD, &pending, MPI_STATUS_IGNORE);
    if (!pending) {
      std::this_thread::sleep_for(kPollPeriod);
      continue;
    }
    int source = 0;
    const std::string request = receive(MPI_ANY_SOURCE, kRequestTag, &source);
    const char kind = request.empty() ? kNothing : request[0];
    try {
      if (kind == kRecord) queue.finish(decode_record(std::string_view(request).substr(1)));
      if (kind == kError)
        throw std::runtime_error(fmt::format("rank {}: {}", source, request.substr(1)));
    } catch (...) {
      queue.fail(std::current_exception());
    }
    const std::optional<RunKey> key = queue.next();
    send(key ? encode_key(*key) : std::string(), source, kReplyTag);
    if (!key) --active;
  }
}

// One worker thread of a rank other than 0; returns the runs it made.
std::size_t work_remotely(const CampaignSpec& spec, const CampaignRunner& runner, std::mutex& mpi) {
  std::size_t ran = 0;
  for (std::string request(1, kNothing);;) {
    std::string reply;
    {
      const std::lock_guard<std::mutex> lock(mpi);
      send(request, 0, kRequestTag);
      reply = receive(0, kReplyTag, nullptr);
    }
    if (reply.empty()) return ran;
    try {
      const auto [family, seed, controller] = decode_key(reply);
      request = kRecord + encode_record(runner.run(family_of(spec, family),
                                                   static_cast<std::uint64_t>(seed), controller));
      ++ran;
    } catch (const std::exception& e) {
      request = kError + std::string(e.what());
    }
  }
}

}  // namespace

bool MpiCampaign::available() {
  return true;
}

MpiCampaign::MpiCampaign() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    throw std::runtime_error(
        "the MPI library cannot serialise calls from several threads (MPI_THREAD_SERIALIZED)");
  }
}

MpiCampaign::~MpiCampaign() {
  MPI_Finalize();
}

int MpiCampaign::rank() const {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int MpiCampaign::size() const {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

int MpiCampaign::ranks_on_node() const {
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int n = 1;
  MPI_Comm_size(node, &n);
  MPI_Comm_free(&node);
  return n;
}

bool MpiCampaign::all(bool ok) const {
  int mine = ok ? 1 : 0, every = 0;
  MPI_Allreduce(&mine, &every, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return every == 1;
}

std::size_t MpiCampaign::run(const CampaignSpec& spec, const CampaignRunner& runner,
                             ResultStore* store, int workers,
                             const std::function<void(const CampaignProgress&)>& progress) const {
  if (workers < 1) throw std::invalid_argument("MpiCampaign::run: needs at least one worker");
  // Every rank must have read the same files (a rank on another machine may not have).
  std::uint64_t mine = config::fnv1a(spec.text + '\0' + spec.base_text), first = mine;
  MPI_Bcast(&first, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  const bool same = mine == first;
  if (!all(same))
    throw std::runtime_error(
        same ? "another rank read another campaign spec or base scenario than rank 0"
             : fmt::format("rank {} read another campaign spec or base scenario than rank 0",
                           rank()));
  int remote = rank() == 0 ? 0 : workers;
  int remote_workers = 0;
  MPI_Reduce(&remote, &remote_workers, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);

  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers));
  if (rank() != 0) {
    std::mutex mpi;
    std::vector<std::size_t> ran(static_cast<std::size_t>(workers), 0);
    for (std::size_t w = 0; w < ran.size(); ++w)
      pool.emplace_back([&, w] { ran[w] = work_remotely(spec, runner, mpi); });
    for (std::thread& t : pool) t.join();
    std::size_t total = 0;
    for (std::size_t n : ran) total += n;
    return total;
  }
  if (store == nullptr) throw std::invalid_argument("MpiCampaign::run: rank 0 needs the store");
  RunQueue queue(spec, *store, progress);
  for (int w = 0; w < workers; ++w) pool.emplace_back([&] { work_on(spec, runner, queue); });
  serve(queue, remote_workers);
  for (std::thread& t : pool) t.join();
  queue.rethrow_error();
  return queue.done();
}

}  // namespace rmpc::campaign

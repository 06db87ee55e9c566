// Rollout slots on MPI ranks: packed requests and replies over MPI_Send / MPI_Recv.
#include "hybridnav/learning/buffers/mpi_rollouts.hpp"

#include <cstring>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"

#ifdef HYBRIDNAV_HAVE_MPI
#include <mpi.h>
#endif

namespace hybridnav::learning {

using core::InputError;

#ifndef HYBRIDNAV_HAVE_MPI

bool mpiBuilt() {
  return false;
}

MpiSession::MpiSession(int*, char***) {
  throw InputError("this hybridnav was built without MPI (install libopenmpi-dev and rebuild)");
}
MpiSession::~MpiSession() = default;

MpiRollouts::MpiRollouts(int, int, int) {
  throw InputError("this hybridnav was built without MPI (install libopenmpi-dev and rebuild)");
}
MpiRollouts::~MpiRollouts() = default;
std::vector<SlotStarted> MpiRollouts::start(const std::vector<SlotStart>&) {
  return {};
}
void MpiRollouts::step(const std::vector<SlotRequest>&, std::vector<SlotReply>&) {}
int MpiRollouts::rankOf(int) const {
  return 0;
}
void MpiRollouts::stopWorkers() {}
void serveMpiRollouts(int, const std::function<std::unique_ptr<Environment>()>&) {
  throw InputError("this hybridnav was built without MPI");
}

#else

namespace {

enum Tag : int { kStart = 1, kStep = 2, kStop = 3, kReply = 4, kError = 5 };

/// Bytes in, bytes out: fixed-size values and length-prefixed vectors and strings.
class Packer {
 public:
  template <class T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void putFloats(const float* data, std::size_t n) {
    put<std::uint64_t>(n);
    const auto* p = reinterpret_cast<const char*>(data);
    bytes_.insert(bytes_.end(), p, p + n * sizeof(float));
  }
  void putString(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class Unpacker {
 public:
  explicit Unpacker(std::vector<char> bytes) : bytes_(std::move(bytes)) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::vector<float> getFloats() {
    const auto n = get<std::uint64_t>();
    need(n * sizeof(float));
    std::vector<float> v(n);
    if (n) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(float));
    at_ += n * sizeof(float);
    return v;
  }
  std::string getString() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(bytes_.data() + at_, n);
    at_ += n;
    return s;
  }

 private:
  void need(std::size_t n) const {
    if (n > bytes_.size() - at_) throw InputError("mpi rollouts: a truncated message");
  }
  std::vector<char> bytes_;
  std::size_t at_ = 0;
};

void send(const Packer& p, int rank, int tag) {
  MPI_Send(p.bytes().data(), static_cast<int>(p.bytes().size()), MPI_BYTE, rank, tag,
           MPI_COMM_WORLD);
}

/// Receives the next message from `rank` (any rank with MPI_ANY_SOURCE); returns its tag.
std::vector<char> receive(int rank, int* tag, int* source = nullptr) {
  MPI_Status status;
  MPI_Probe(rank, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::vector<char> bytes(static_cast<std::size_t>(count));
  MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  *tag = status.MPI_TAG;
  if (source) *source = status.MPI_SOURCE;
  return bytes;
}

Eigen::VectorXf toVector(const std::vector<float>& v) {
  return Eigen::Map<const Eigen::VectorXf>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

bool mpiBuilt() {
  return true;
}

MpiSession::MpiSession(int* argc, char*** argv) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) MPI_Init(argc, argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

MpiRollouts::MpiRollouts(int slots, int observation_dim, int action_dim)
    : slots_(slots), observation_dim_(observation_dim), action_dim_(action_dim) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks_);
  if (rank != 0 || ranks_ < 2)
    throw InputError(
        "mpi rollouts: need rank 0 of at least 2 MPI ranks (run under mpirun -n K "
        "with K >= 2), this is rank " +
        std::to_string(rank) + " of " + std::to_string(ranks_));
  if (slots < 1) throw InputError("mpi rollouts: at least one slot is needed");
}

MpiRollouts::~MpiRollouts() {
  stopWorkers();
}

int MpiRollouts::rankOf(int slot) const {
  return 1 + slot % (ranks_ - 1);
}

void MpiRollouts::stopWorkers() {
  if (stopped_) return;
  stopped_ = true;
  for (int r = 1; r < ranks_; ++r) send(Packer(), r, kStop);
}

std::vector<SlotStarted> MpiRollouts::start(const std::vector<SlotStart>& starts) {
  if (static_cast<int>(starts.size()) != slots_)
    throw InputError("mpi rollouts: " + std::to_string(starts.size()) + " starts for " +
                     std::to_string(slots_) + " slots");
  for (int r = 1; r < ranks_; ++r) {
    Packer p;
    for (int e = 0; e < slots_; ++e) {
      if (rankOf(e) != r) continue;
      const SlotStart& s = starts[static_cast<std::size_t>(e)];
      p.put<std::uint8_t>(s.restore ? 1 : 0);
      p.putString(s.state);
      p.put<std::uint64_t>(s.seed);
      p.putFloats(s.replay.data(), s.replay.size());
    }
    send(p, r, kStart);
  }
  std::vector<SlotStarted> out(static_cast<std::size_t>(slots_));
  for (int r = 1; r < ranks_; ++r) {
    int tag = 0;
    Unpacker u(receive(r, &tag));
    if (tag == kError) {
      stopWorkers();
      throw InputError(u.getString());
    }
    for (int e = 0; e < slots_; ++e) {
      if (rankOf(e) != r) continue;
      out[static_cast<std::size_t>(e)].state = u.getString();
      out[static_cast<std::size_t>(e)].obs = toVector(u.getFloats());
    }
  }
  return out;
}

void MpiRollouts::step(const std::vector<SlotRequest>& requests, std::vector<SlotReply>& replies) {
  const int active = static_cast<int>(requests.size());
  if (active > slots_)
    throw InputError("mpi rollouts: " + std::to_string(active) + " requests for " +
                     std::to_string(slots_) + " slots");
  replies.resize(requests.size());
  for (int r = 1; r < ranks_; ++r) {
    Packer p;
    std::int32_t count = 0;  // a short last round steps only the first slots
    for (int e = 0; e < active; ++e) count += rankOf(e) == r;
    p.put<std::int32_t>(count);
    for (int e = 0; e < active; ++e) {
      if (rankOf(e) != r) continue;
      const SlotRequest& q = requests[static_cast<std::size_t>(e)];
      p.putFloats(q.action.data(), static_cast<std::size_t>(q.action.size()));
      p.put<std::uint64_t>(q.next_seed);
    }
    send(p, r, kStep);
  }
  for (int r = 1; r < ranks_; ++r) {
    int tag = 0;
    Unpacker u(receive(r, &tag));
    if (tag == kError) {
      stopWorkers();
      throw InputError(u.getString());
    }
    for (int e = 0; e < active; ++e) {
      if (rankOf(e) != r) continue;
      SlotReply& reply = replies[static_cast<std::size_t>(e)];
      reply.step.obs = toVector(u.getFloats());
      reply.step.reward = u.get<double>();
      const auto flags = u.get<std::uint8_t>();
      reply.step.terminated = flags & 1;
      reply.step.truncated = flags & 2;
      reply.step.success = flags & 4;
      reply.step.collision = flags & 8;
      if (reply.step.terminated || reply.step.truncated) {
        reply.state = u.getString();
        reply.reset_obs = toVector(u.getFloats());
      }
    }
  }
}

void serveMpiRollouts(int slots, const std::function<std::unique_ptr<Environment>()>& make_env) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  std::vector<std::unique_ptr<Environment> > envs;  // this rank's slots, in slot order
  std::string error;
  try {
    for (int e = 0; e < slots; ++e)
      if (1 + e % (ranks - 1) == rank) envs.push_back(make_env());
  } catch (const std::exception& e) {
    error = e.what();
  }
  for (;;) {
    int tag = 0;
    Unpacker u(receive(0, &tag));
    if (tag == kStop) return;
    Packer p;
    try {
      if (!error.empty()) throw InputError(error);
      if (tag == kStart) {
        for (auto& env : envs) {
          SlotStart s;
          s.restore = u.get<std::uint8_t>() != 0;
          s.state = u.getString();
          s.seed = u.get<std::uint64_t>();
          s.replay = u.getFloats();
          const SlotStarted started = startSlot(*env, s);
          p.putString(started.state);
          p.putFloats(started.obs.data(), static_cast<std::size_t>(started.obs.size()));
        }
      } else if (tag == kStep) {
        const auto count = u.get<std::int32_t>();
        if (count < 0 || count > static_cast<std::int32_t>(envs.size()))
          throw InputError("mpi rollouts: " + std::to_string(count) + " requests for " +
                           std::to_string(envs.size()) + " slots");
        for (std::int32_t k = 0; k < count; ++k) {
          Environment& env = *envs[static_cast<std::size_t>(k)];
          const std::vector<float> action = u.getFloats();
          SlotRequest q{toVector(action), u.get<std::uint64_t>()};
          SlotReply reply;
          stepSlot(env, q, reply);
          const StepResult& s = reply.step;
          p.putFloats(s.obs.data(), static_cast<std::size_t>(s.obs.size()));
          p.put<double>(s.reward);
          p.put<std::uint8_t>((s.terminated ? 1 : 0) | (s.truncated ? 2 : 0) | (s.success ? 4 : 0) |
                              (s.collision ? 8 : 0));
          if (s.terminated || s.truncated) {
            p.putString(reply.state);
            p.putFloats(reply.reset_obs.data(), static_cast<std::size_t>(reply.reset_obs.size()));
          }
        }
      }
      send(p, 0, kReply);
    } catch (const std::exception& e) {
      Packer err;
      err.putString("rank " + std::to_string(rank) + ": " + e.what());
      send(err, 0, kError);
    }
  }
}

#endif

}  // namespace hybridnav::learning

// The MPI process group. Rank 0 deals tiles on request (dynamic load balancing) from its main thread while its
// own threads render tiles from the same counter; every other rank asks for its next chunk before rendering the
// current one, so the answer is there when it is needed. Only main threads call MPI (MPI_THREAD_FUNNELED).
#include "dist/mpi_group.h"

#include <fmt/core.h>
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>
#include <thread>
#include <type_traits>
#include <vector>

#include "core/duration.h"
#include "render/progress.h"

namespace ct {
namespace {

enum Tag : int { kRequest = 1, kChunk = 2, kResult = 3, kMessage = 4 };

/// Tiles [first, first + count) in dealing order; count 0 means there are no more.
struct Chunk {
  int first = 0, count = 0;
};

std::string hostName() {
  char name[MPI_MAX_PROCESSOR_NAME];
  int length = 0;
  MPI_Get_processor_name(name, &length);
  return std::string(name, static_cast<size_t>(length));
}

[[noreturn]] void abortJob(int rank, const std::string& what) {
  fmt::print(stderr, "conetrace render: rank {} on {} failed: {}; ending the job, no image is written\n", rank,
             hostName(), what);
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();  // MPI_Abort does not return
}

/// Runs `f`; any exception it throws ends the whole job (abortJob), but std::invalid_argument (bad settings, thrown
/// on every rank alike) passes when `passBadSettings`, to be reported by every rank through agree().
template <class F>
void endJobOnFailure(int rank, bool passBadSettings, F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    if (passBadSettings) throw;
    abortJob(rank, e.what());
  } catch (const std::exception& e) {
    abortJob(rank, e.what());
  } catch (...) {
    abortJob(rank, "unknown error");
  }
}

/// The test hook CONETRACE_MPI_FAIL_RANK=R (tests/mpi_test.sh): rank R throws after rendering its first tile, so
/// that a failure on any rank is seen to end the whole job. Read here only.
class InjectedFailure {
 public:
  explicit InjectedFailure(int rank) {
    const char* value = std::getenv("CONETRACE_MPI_FAIL_RANK");
    m_armed = value != nullptr && std::to_string(rank) == value;
  }
  void tileDone() const {
    if (m_armed) throw std::runtime_error("injected failure after the first tile (CONETRACE_MPI_FAIL_RANK)");
  }

 private:
  bool m_armed = false;
};

/// The pixels of one chunk as a worker renders them and rank 0 unpacks them: tile after tile, each tile's rectangle
/// row by row. A worker holds only these, never a whole frame.
class ChunkPixels {
 public:
  ChunkPixels(const TileRenderer& tiles, Chunk c) : m_tiles(tiles), m_chunk(c) {
    size_t n = 0;
    for (int t = c.first; t < c.first + c.count; ++t) {
      const TileRect r = tiles.tileRect(t);
      m_tileStart.push_back(n);
      n += static_cast<size_t>(r.x1 - r.x0) * static_cast<size_t>(r.y1 - r.y0);
    }
    m_pixels.resize(n);
  }
  /// Pixel (rect.x0, y) of `tile`, as TileRenderer::TileRows wants it.
  Color* row(int tile, int y) {
    const TileRect r = m_tiles.tileRect(tile);
    return m_pixels.data() + m_tileStart[static_cast<size_t>(tile - m_chunk.first)] +
           static_cast<size_t>(y - r.y0) * static_cast<size_t>(r.x1 - r.x0);
  }
  /// The message for rank 0: the chunk, then the pixels.
  std::vector<std::byte> message() const {
    std::vector<std::byte> out(sizeof(Chunk) + m_pixels.size() * sizeof(Color));
    std::memcpy(out.data(), &m_chunk, sizeof(Chunk));
    std::memcpy(out.data() + sizeof(Chunk), m_pixels.data(), m_pixels.size() * sizeof(Color));
    return out;
  }

 private:
  const TileRenderer& m_tiles;
  Chunk m_chunk;
  std::vector<size_t> m_tileStart;
  std::vector<Color> m_pixels;
};

/// Copies a chunk's message (ChunkPixels::message) into the image; returns its tile count. Throws on a malformed
/// message.
int unpackTiles(const TileRenderer& tiles, const std::vector<std::byte>& in, Image& image) {
  Chunk c;
  if (in.size() < sizeof(Chunk)) throw std::runtime_error("truncated tile message");
  std::memcpy(&c, in.data(), sizeof(Chunk));
  size_t at = sizeof(Chunk);
  for (int t = c.first; t < c.first + c.count; ++t) {
    const TileRect r = tiles.tileRect(t);
    const size_t row = static_cast<size_t>(r.x1 - r.x0) * sizeof(Color);
    for (int y = r.y0; y < r.y1; ++y, at += row) {
      if (at + row > in.size()) throw std::runtime_error("truncated tile message");
      std::memcpy(&image.at(r.x0, y), in.data() + at, row);
    }
  }
  return c.count;
}

/// The next `want` tiles of the shared counter.
Chunk take(std::atomic<int>& next, int total, int want) {
  const int first = next.fetch_add(want);
  return first >= total ? Chunk{total, 0} : Chunk{first, std::min(want, total - first)};
}

/// Rank 0's side: answers the other ranks' requests from one tile counter and assembles their results, while a
/// thread renders rank 0's own tiles from the same counter.
class Dealer {
 public:
  Dealer(TileRenderer& tiles, const RenderOptions& options, int totalThreads, int ranks, Image& image)
      : m_tiles(tiles),
        m_failure(0),
        m_image(image),
        m_total(tiles.tileCount()),
        m_progress(options.progress, options.estimate, m_total, totalThreads),
        m_workers(static_cast<size_t>(ranks)),
        m_rankTiles(static_cast<size_t>(ranks), 0),
        m_active(ranks - 1) {}

  /// Runs until every tile is in the image; returns the seconds spent copying received tiles into it.
  double run() {
    std::thread local([this] { renderLocally(); });
    try {
      while (m_active > 0 && !(m_localDone && m_localError)) serveOne();
    } catch (const std::exception& e) {
      abortJob(0, e.what());  // ends the local thread with the process
    }
    local.join();
    if (m_localError) std::rethrow_exception(m_localError);
    m_rankTiles[0] = m_localTiles;
    return m_assemblySeconds;
  }

  /// Tiles rendered by each rank.
  const std::vector<int>& rankTiles() const { return m_rankTiles; }

 private:
  struct Worker {
    bool toldDone = false, finished = false;
    int outstanding = 0;  ///< chunks dealt whose pixels have not arrived
  };

  void renderLocally() {
    try {
      m_tiles.render(TileRenderer::countingUpTo(m_next, m_total), m_image, [this](int) {
        ++m_localTiles;
        m_progress.tilesDone(1);
        m_failure.tileDone();
      });
    } catch (...) {
      m_localError = std::current_exception();
    }
    m_localDone = true;
  }

  /// Handles one message if there is one, else sleeps briefly (a blocking receive would spin a core).
  void serveOne() {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      return;
    }
    int bytes = 0;
    MPI_Get_count(&st, MPI_BYTE, &bytes);
    m_buffer.resize(static_cast<size_t>(bytes));
    MPI_Recv(m_buffer.data(), bytes, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    Worker& w = m_workers[static_cast<size_t>(st.MPI_SOURCE)];
    if (st.MPI_TAG == kRequest) {
      int want = 1;
      std::memcpy(&want, m_buffer.data(), std::min(sizeof want, m_buffer.size()));
      const Chunk c = take(m_next, m_total, std::max(1, want));
      MPI_Send(&c, 2, MPI_INT, st.MPI_SOURCE, kChunk, MPI_COMM_WORLD);
      if (c.count > 0)
        ++w.outstanding;
      else
        w.toldDone = true;
    } else if (st.MPI_TAG == kResult) {
      const auto t0 = SteadyClock::now();
      const int got = unpackTiles(m_tiles, m_buffer, m_image);
      m_assemblySeconds += secondsSince(t0);
      m_progress.tilesDone(got);
      m_rankTiles[static_cast<size_t>(st.MPI_SOURCE)] += got;
      --w.outstanding;
    }
    if (w.toldDone && w.outstanding == 0 && !w.finished) {
      w.finished = true;
      --m_active;
    }
  }

  TileRenderer& m_tiles;
  const InjectedFailure m_failure;
  Image& m_image;
  int m_total;
  RenderProgress m_progress;
  std::atomic<int> m_next{0};
  std::vector<Worker> m_workers;
  std::vector<int> m_rankTiles;
  std::atomic<int> m_localTiles{0};
  int m_active;
  double m_assemblySeconds = 0;
  std::vector<std::byte> m_buffer;
  std::exception_ptr m_localError;
  std::atomic<bool> m_localDone{false};
};

/// Every other rank: asks rank 0 for chunks of two tiles per thread and sends their pixels back.
void workForRoot(TileRenderer& tiles, int rank) {
  const InjectedFailure failure(rank);
  const int want = 2 * tiles.threads();
  const auto request = [&] { MPI_Send(&want, 1, MPI_INT, 0, kRequest, MPI_COMM_WORLD); };
  const auto receive = [] {
    Chunk c;
    MPI_Recv(&c, 2, MPI_INT, 0, kChunk, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return c;
  };
  request();
  for (Chunk current = receive(); current.count > 0; current = receive()) {
    request();  // the next chunk is dealt while this one renders
    ChunkPixels pixels(tiles, current);
    std::atomic<int> next{current.first};
    tiles.render(TileRenderer::countingUpTo(next, current.first + current.count),
                 [&pixels](int tile, int y) { return pixels.row(tile, y); }, [&failure](int) { failure.tileDone(); });
    const std::vector<std::byte> packed = pixels.message();
    MPI_Send(packed.data(), static_cast<int>(packed.size()), MPI_BYTE, 0, kResult, MPI_COMM_WORLD);
  }
}

/// Sums the counters of every rank on rank 0. RenderCounters holds only uint64 counters (stats.h).
RenderCounters sumCounters(const RenderCounters& mine) {
  static_assert(std::is_trivially_copyable_v<RenderCounters> && sizeof(RenderCounters) % sizeof(uint64_t) == 0);
  constexpr int kWords = sizeof(RenderCounters) / sizeof(uint64_t);
  uint64_t in[kWords], out[kWords];
  std::memcpy(in, &mine, sizeof in);
  MPI_Reduce(in, out, kWords, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
  RenderCounters sum;
  std::memcpy(&sum, out, sizeof out);
  return sum;
}

class MpiGroup final : public ProcessGroup {
 public:
  MpiGroup() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &m_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &m_size);
    if (provided < MPI_THREAD_FUNNELED)  // rank 0 renders on threads while its main thread calls MPI
      abortJob(m_rank, fmt::format("this MPI library gives thread level {}, conetrace needs MPI_THREAD_FUNNELED ({})",
                                   provided, MPI_THREAD_FUNNELED));
  }
  ~MpiGroup() override { MPI_Finalize(); }

  int rank() const override { return m_rank; }
  int size() const override { return m_size; }

  int agree(int code, const std::string& message) override {
    int worst = 0;
    MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (worst == 0) return 0;
    const int mine = code != 0 ? m_rank : m_size;
    int first = 0;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (first == 0 || m_size == 1) {
      if (m_rank == 0) fmt::print(stderr, "{}\n", message);
    } else if (m_rank == first) {
      const std::string named = fmt::format("{} (rank {} on {})", message, m_rank, hostName());
      MPI_Send(named.data(), static_cast<int>(named.size()), MPI_CHAR, 0, kMessage, MPI_COMM_WORLD);
    } else if (m_rank == 0) {
      MPI_Status st;
      MPI_Probe(first, kMessage, MPI_COMM_WORLD, &st);
      int length = 0;
      MPI_Get_count(&st, MPI_CHAR, &length);
      std::string text(static_cast<size_t>(length), '\0');
      MPI_Recv(text.data(), length, MPI_CHAR, first, kMessage, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      fmt::print(stderr, "{}\n", text);
    }
    return worst;
  }

  RenderResult render(const Scene& scene, const RenderOptions& options) override {
    // Bad settings throw std::invalid_argument here on every rank alike, before any message is exchanged, so
    // every rank reports them through agree; any other failure is one rank's own and ends the job.
    std::optional<TileRenderer> built;
    endJobOnFailure(m_rank, true, [&] { built.emplace(scene, options); });
    TileRenderer& tiles = *built;
    RenderResult result;
    result.ranks = m_size;
    endJobOnFailure(m_rank, false, [&] {
      int threads = tiles.threads();
      MPI_Allreduce(MPI_IN_PLACE, &threads, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
      const auto start = SteadyClock::now();
      if (m_rank == 0) {
        result.image = Image(scene.render.width, scene.render.height);
        Dealer dealer(tiles, options, threads, m_size, result.image);
        result.assemblySeconds = dealer.run();
        result.rankTiles = dealer.rankTiles();
      } else {
        workForRoot(tiles, m_rank);
      }
      result.renderSeconds = secondsSince(start);
      result.counters = sumCounters(tiles.counters());
      double setup = tiles.setupSeconds();
      MPI_Reduce(m_rank == 0 ? MPI_IN_PLACE : &setup, &setup, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
      result.setupSeconds = setup;
      result.threads = threads;
    });
    return result;
  }

 private:
  int m_rank = 0, m_size = 1;
};

}  // namespace

bool mpiAvailable() { return true; }

std::unique_ptr<ProcessGroup> makeMpiGroup() { return std::make_unique<MpiGroup>(); }

}  // namespace ct

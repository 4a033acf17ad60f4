#include "cone/cone_buffer.h"
#include "estimators/cone_reflection.h"
#include "render/shading_point.h"

namespace ct {

ThreadScratch::ThreadScratch() : lightSamples(kLightBatch), shadowRays(kLightBatch) {}
ThreadScratch::~ThreadScratch() = default;
ThreadScratch::ThreadScratch(ThreadScratch&&) noexcept = default;

}  // namespace ct

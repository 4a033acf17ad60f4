// _conetrace: the compiled half of the Python module. Scenes are parsed by the same loader as the CLI and rendered
// by the same renderer, so images are bit-identical to `conetrace render`; conetrace/__init__.py is the API.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <future>
#include <thread>

#include "io/image_compare.h"
#include "io/image_io.h"
#include "render/render_stats.h"
#include "render/renderer.h"
#include "scene/scene_json.h"

namespace py = pybind11;

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

py::array_t<float> toArray(const ct::Image& img) {
  py::array_t<float> a({img.height, img.width, 3});
  float* out = a.mutable_data();
  for (const ct::Color& c : img.pixels) {
    *out++ = c.r;
    *out++ = c.g;
    *out++ = c.b;
  }
  return a;
}

ct::Image toImage(const FloatArray& a, const char* name) {
  if (a.ndim() != 3 || a.shape(2) != 3)
    throw py::value_error(std::string(name) + ": expected an array of shape (H, W, 3)");
  ct::Image img(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
  const float* in = a.data();
  for (ct::Color& c : img.pixels) c = {in[0], in[1], in[2]}, in += 3;
  return img;
}

py::object toPython(const nlohmann::ordered_json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

/// Renders on a separate thread with the GIL released; every 50 ms the calling thread takes the GIL to run
/// Python's signal handlers, and a pending KeyboardInterrupt (Ctrl-C) cancels the render.
ct::RenderResult renderInterruptibly(const ct::Scene& scene, ct::RenderOptions options) {
  std::atomic<bool> cancel{false};
  options.cancel = &cancel;
  std::future<ct::RenderResult> job;
  {
    py::gil_scoped_release release;
    job = std::async(std::launch::async, [&] { return ct::renderScene(scene, options); });
  }
  for (;;) {
    bool finished;
    {
      py::gil_scoped_release release;
      finished = job.wait_for(std::chrono::milliseconds(50)) == std::future_status::ready;
    }
    if (finished) return job.get();
    if (PyErr_CheckSignals() != 0) {
      cancel = true;
      {
        py::gil_scoped_release release;
        job.wait();
      }
      try {
        job.get();
      } catch (const ct::RenderCancelled&) {
      }
      throw py::error_already_set();
    }
  }
}

py::tuple render(const ct::Scene& scene, int threads, const std::string& aov, bool progress) {
  ct::RenderOptions options;
  const std::optional<ct::Aov> parsed = ct::parseAov(aov);
  if (!parsed) throw py::value_error("aov must be 'color' or 'visibility', got '" + aov + "'");
  options.aov = *parsed;
  options.threads = threads;
  options.progress = progress;
  options.estimate = progress;
  const ct::RenderResult result = renderInterruptibly(scene, options);
  return py::make_tuple(toArray(result.image), toPython(ct::renderStatsJson(scene.render, result, options.aov)));
}

py::dict compare(const FloatArray& a, const FloatArray& b) {
  const ct::ImageMetrics m = ct::compareImages(toImage(a, "a"), toImage(b, "b"));
  py::dict d;
  d["rmse"] = m.rmse;
  d["psnr"] = m.psnr;
  d["mean_rel_error"] = m.meanRelError;
  d["ssim"] = m.ssim;
  return d;
}

}  // namespace

PYBIND11_MODULE(_conetrace, m) {
  m.doc() = "conetrace's compiled core; use the conetrace package";
  py::register_exception<ct::SceneError>(m, "NativeSceneError", PyExc_ValueError);

  py::class_<ct::Scene>(m, "NativeScene")
      .def_property_readonly("width", [](const ct::Scene& s) { return s.render.width; })
      .def_property_readonly("height", [](const ct::Scene& s) { return s.render.height; })
      .def_property_readonly("source", [](const ct::Scene& s) { return s.sourcePath; });

  m.def("load_file", [](const std::string& path) { return ct::loadSceneOrGltfFile(path); }, py::arg("path"), "Load a scene file exactly as `conetrace render` does");
  m.def("is_gltf_path", &ct::isGltfPath, py::arg("path"), "True for a .gltf or .glb path, as the CLI decides");
  m.def("parse_text", &ct::parseSceneText, py::arg("text"), py::arg("source_name"), py::arg("base_dir"),
        "Parse scene JSON text; mesh paths are relative to base_dir");
  m.def("render", &render, py::arg("scene"), py::arg("threads") = 0, py::arg("aov") = "color",
        py::arg("progress") = false);
  m.def("compare", &compare, py::arg("a"), py::arg("b"));
  m.def("read_image", [](const std::string& path) { return toArray(ct::readImage(path)); }, py::arg("path"));
  m.def("write_image", [](const std::string& path, const FloatArray& a) { ct::writeImage(path, toImage(a, "image")); },
        py::arg("path"), py::arg("image"));
  m.attr("__version__") = CONETRACE_VERSION;
}

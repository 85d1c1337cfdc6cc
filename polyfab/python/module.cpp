// The polyfab Python module: the facade with keyword options, numpy arrays out and in.
#include <polyfab/fabrication/plan.h>
#include <polyfab/fabrication/printer.h>
#include <polyfab/io/mesh_io.h>
#include <polyfab/polyfab.h>
#include <polyfab/vdbcore/version.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <memory>
#include <optional>
#include <string>

namespace py = pybind11;

namespace polyfab::python {

namespace {

using Shared = std::shared_ptr<Result>;

/// The keyword options of decompose() and decompose_arrays(), as the facade's Options.
struct Keywords {
  std::string cuts = "paper";
  int resolution = 0;
  double scale = 0;
  double snapTolerance = vdbcore::SnapOptions{}.snapTolerance;
  double alignTolerance = vdbcore::SnapOptions{}.alignTolerance;
  std::string until = "pieces";
  int quadSize = 1;
  std::string interfaces = "smooth";
  int threads = 0;
  std::string skin = "auto";
  bool keepOpen = false;
  // Bare meshes (decompose_mesh): the voxel polycube.
  int cells = vdbcore::VoxelOptions{}.cells;
  double cellSize = 0;
  std::string align = "auto";
  bool repair = false;
  // The print plan (as the CLI's --printer ...): runs when printer is given.
  fabrication::PrintRequest print;

  Options options() const {
    Options o;
    o.sweep.mode = sweep::cutModeFromString(cuts);
    if (resolution < 0) throw InputError("", 0, "resolution must be positive (0 = automatic)");
    if (scale < 0) throw InputError("", 0, "scale must be positive (0 = automatic)");
    o.lattice.resolution = resolution;
    o.lattice.scale = scale;
    o.lattice.snapTolerance = snapTolerance;
    o.lattice.alignTolerance = alignTolerance;
    o.until = stageFromString(until);
    o.mapping.quadSize = quadSize;
    if (interfaces != "smooth" && interfaces != "planar")
      throw InputError("", 0, "unknown interfaces '" + interfaces + "'", "use smooth or planar");
    o.mapping.interfaces =
        interfaces == "planar" ? mapping::InterfaceMode::Planar : mapping::InterfaceMode::Smooth;
    o.threads = threads;
    o.mapping.skin = mapping::skinModeFromString(skin);
    o.mapping.mergeOpenPieces = !keepOpen;
    o.voxel.cells = cells;
    o.voxel.cellSize = cellSize;
    o.voxel.align = vdbcore::alignFromString(align);
    o.repair = repair;
    o.print = fabrication::planOptions(print);
    if (o.print && o.until != Stage::Pieces)
      throw InputError("", 0, "printer plans the pieces, so it needs until='pieces'",
                       "leave until out or give until='pieces'");
    return o;
  }
};

/// Each keyword and how it sets its option, in the order the error message lists them.
struct Keyword {
  const char* name;
  void (*set)(Keywords&, py::handle);
};
const Keyword kKeywords[] = {
    {"cuts", [](Keywords& k, py::handle v) { k.cuts = py::cast<std::string>(v); }},
    {"resolution", [](Keywords& k, py::handle v) { k.resolution = py::cast<int>(v); }},
    {"scale", [](Keywords& k, py::handle v) { k.scale = py::cast<double>(v); }},
    {"snap_tolerance", [](Keywords& k, py::handle v) { k.snapTolerance = py::cast<double>(v); }},
    {"align_tolerance", [](Keywords& k, py::handle v) { k.alignTolerance = py::cast<double>(v); }},
    {"until", [](Keywords& k, py::handle v) { k.until = py::cast<std::string>(v); }},
    {"quad_size", [](Keywords& k, py::handle v) { k.quadSize = py::cast<int>(v); }},
    {"interfaces", [](Keywords& k, py::handle v) { k.interfaces = py::cast<std::string>(v); }},
    {"threads", [](Keywords& k, py::handle v) { k.threads = py::cast<int>(v); }},
    {"skin", [](Keywords& k, py::handle v) { k.skin = py::cast<std::string>(v); }},
    {"keep_open", [](Keywords& k, py::handle v) { k.keepOpen = py::cast<bool>(v); }},
    {"cells", [](Keywords& k, py::handle v) { k.cells = py::cast<int>(v); }},
    {"cell_size", [](Keywords& k, py::handle v) { k.cellSize = py::cast<double>(v); }},
    {"align", [](Keywords& k, py::handle v) { k.align = py::cast<std::string>(v); }},
    {"repair", [](Keywords& k, py::handle v) { k.repair = py::cast<bool>(v); }},
    {"printer", [](Keywords& k, py::handle v) { k.print.printer = py::cast<std::string>(v); }},
    {"units", [](Keywords& k, py::handle v) { k.print.units = py::cast<std::string>(v); }},
    {"model_size", [](Keywords& k, py::handle v) { k.print.modelSize = py::cast<double>(v); }},
    {"clearance", [](Keywords& k, py::handle v) { k.print.clearance = py::cast<double>(v); }},
    {"merge", [](Keywords& k, py::handle v) { k.print.merge = py::cast<std::string>(v); }},
    {"min_thickness",
     [](Keywords& k, py::handle v) { k.print.minThickness = py::cast<double>(v); }},
    {"overhang", [](Keywords& k, py::handle v) { k.print.overhang = py::cast<double>(v); }},
};

/// The keyword options from **kwargs; an unknown keyword is an error naming the known ones.
Keywords keywords(const py::kwargs& kwargs) {
  Keywords k;
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::cast<std::string>(key);
    const Keyword* it = std::find_if(std::begin(kKeywords), std::end(kKeywords),
                                     [&](const Keyword& w) { return name == w.name; });
    if (it != std::end(kKeywords)) {
      it->set(k, value);
      continue;
    }
    std::string known;
    for (const Keyword& w : kKeywords)
      known += std::string(known.empty()                   ? ""
                           : &w == std::end(kKeywords) - 1 ? " or "
                                                           : ", ") +
               w.name;
    throw InputError("", 0, "unknown keyword '" + name + "'", "use " + known);
  }
  return k;
}

const char* kKeywordDoc =
    "Keywords: cuts ('paper', 'local', 'minimal'), resolution (0 = automatic), scale, "
    "snap_tolerance, align_tolerance, until ('lattice', 'cuboids', 'pieces'), quad_size, "
    "interfaces ('smooth', 'planar'), threads (0 = all cores), skin ('auto', 'exact', 'lattice'), "
    "keep_open (exact skin: keep cut pieces that do not close instead of merging them); "
    "for bare meshes cells (along the longest side), cell_size (model units, overrides cells), "
    "align ('auto', 'none'), repair (rebuild a broken surface from a level set). "
    "Print plan (runs when printer is given): printer ('WxDxH' in mm or 'prusa-mk4', "
    "'prusa-mini', 'bambu-x1', 'ender3', 'voron-350'), units ('mm', 'cm', 'm', 'in'), "
    "model_size (mm of the longest side), clearance (mm, default 1), merge ('free', 'box', "
    "'none'), min_thickness (mm, default 3), overhang (degrees, default 45).";

/// A copy of @a rows x 3 values as a numpy array of shape (rows, 3).
template <class T, class RowT>
py::array_t<T> rows3(const std::vector<RowT>& rows) {
  py::array_t<T> out({py::ssize_t(rows.size()), py::ssize_t(3)});
  auto view = out.template mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int c = 0; c < 3; ++c) view(py::ssize_t(i), c) = T(rows[i][c]);
  return out;
}

std::vector<Eigen::Vector3d> points(const py::array_t<double, py::array::forcecast>& a,
                                    const char* name) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw InputError("", 0, std::string(name) + " must have shape (n, 3)");
  auto view = a.unchecked<2>();
  std::vector<Eigen::Vector3d> out(std::size_t(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    out[std::size_t(i)] = {view(i, 0), view(i, 1), view(i, 2)};
  return out;
}

/// Rows of an integer array of shape (m, k) as faces of k vertices.
io::FaceList rowsOf(const py::array_t<long long, py::array::forcecast>& a, int k,
                    const char* name) {
  if (a.ndim() != 2 || a.shape(1) != k)
    throw InputError("", 0, std::string(name) + " must have shape (m, " + std::to_string(k) + ")");
  auto view = a.unchecked<2>();
  io::FaceList out;
  out.assignUniform(std::size_t(a.shape(0)), std::size_t(k));
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (int c = 0; c < k; ++c) {
      const long long v = view(i, c);
      if (v < 0 || v > std::numeric_limits<int>::max())
        throw InputError("", 0,
                         std::string(name) + " row " + std::to_string(i) + " has index " +
                             std::to_string(v) + " out of range",
                         "give 0-based vertex indices");
      out[std::size_t(i)][std::size_t(c)] = int(v);
    }
  return out;
}

Shared run(vdbcore::MeshPair pair, const Options& options) {
  py::gil_scoped_release release;
  return std::make_shared<Result>(polyfab::decompose(std::move(pair), options));
}

Shared runMesh(io::TriMesh mesh, const Options& options, const std::string& name) {
  py::gil_scoped_release release;
  return std::make_shared<Result>(polyfab::decomposeMesh(std::move(mesh), options, name));
}

/// One piece of a result (keeps the result alive).
struct PyPiece {
  Shared result;
  std::size_t index;
  const Piece& piece() const { return result->pieces[index]; }
};

py::dict counts(const Result& r) {
  const Counts c = r.counts();
  py::dict d;
  d["pieces"] = c.pieces;
  d["surface"] = c.surface;
  d["internal"] = c.internal;
  return d;
}

/// The plan's counts, or None without a printer.
py::object planSummary(const Result& r) {
  if (!r.plan) return py::none();
  const fabrication::Plan& p = *r.plan;
  py::dict d;
  d["pieces_before"] = p.piecesBefore;
  d["pieces_after"] = p.pieces.size();
  d["lower_bound"] = p.lowerBound;
  d["plates"] = p.plates;
  d["proven_optimal"] = p.exact;
  d["slivers"] = p.slivers;
  d["unfitting"] = p.unfitting;
  d["mm_per_unit"] = p.millimetresPerUnit;
  return std::move(d);
}

void write(const Shared& r, const std::filesystem::path& outdir, const std::string& format,
           double explode, bool timings, bool preview, bool orient) {
  OutputOptions o;
  o.orient = orient;
  o.pieces.format = output::outputFormatFromString(format);
  o.pieces.explode = explode;
  o.timings = timings;
  o.preview = preview;
  py::gil_scoped_release release;
  writeOutputs(*r, outdir, o);
}

}  // namespace

/// Define the module's classes, functions and exceptions.
void bind(py::module_& m) {
  m.doc() =
      "polyfab: split a 3D model into pieces that are easier to fabricate, through its polycube "
      "map (Cherchi et al., Polycube-based Decomposition for Fabrication).";
  m.attr("__version__") = vdbcore::version();

  static py::exception<Error> error(m, "Error");
  static py::exception<InputError> inputError(m, "InputError", error.ptr());
  static py::exception<IoError> ioError(m, "IoError", error.ptr());
  static py::exception<GeometryError> geometryError(m, "GeometryError", error.ptr());
  static py::exception<Cancelled> cancelled(m, "Cancelled", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(inputError.ptr(), e.what());
    } catch (const IoError& e) {
      PyErr_SetString(ioError.ptr(), e.what());
    } catch (const GeometryError& e) {
      PyErr_SetString(geometryError.ptr(), e.what());
    } catch (const Cancelled& e) {
      PyErr_SetString(cancelled.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  py::class_<PyPiece>(m, "Piece", "One piece in model space, as its own triangle mesh.")
      .def_property_readonly("id", [](const PyPiece& p) { return p.piece().id; })
      .def_property_readonly("cuboids", [](const PyPiece& p) { return p.piece().cuboids; })
      .def_property_readonly("internal", [](const PyPiece& p) { return p.piece().internal; })
      .def_property_readonly(
          "vertices", [](const PyPiece& p) { return rows3<double>(p.piece().vertices); },
          "float64 array (n, 3), model space")
      .def_property_readonly(
          "triangles", [](const PyPiece& p) { return rows3<std::int32_t>(p.piece().triangles); },
          "int32 array (m, 3), outward")
      .def_property_readonly(
          "tags",
          [](const PyPiece& p) {
            const auto& tags = p.piece().tags;
            py::array_t<std::uint8_t> out(py::ssize_t(tags.size()));
            auto view = out.mutable_unchecked<1>();
            for (std::size_t i = 0; i < tags.size(); ++i)
              view(py::ssize_t(i)) = tags[i] == mapping::FaceTag::Skin ? 0 : 1;
            return out;
          },
          "uint8 per triangle: 0 skin (the model's surface), 1 interface (a cut)")
      .def_property_readonly("volume", [](const PyPiece& p) { return p.piece().volume; })
      .def_property_readonly("bbox",
                             [](const PyPiece& p) {
                               const Piece& q = p.piece();
                               return py::make_tuple(
                                   py::make_tuple(q.bboxMin[0], q.bboxMin[1], q.bboxMin[2]),
                                   py::make_tuple(q.bboxMax[0], q.bboxMax[1], q.bboxMax[2]));
                             })
      .def_property_readonly("is_ball", [](const PyPiece& p) { return p.piece().check.isBall(); })
      .def_property_readonly("check", [](const PyPiece& p) { return p.piece().check.describe(); })
      .def("__repr__", [](const PyPiece& p) {
        return "<polyfab.Piece " + std::to_string(p.piece().id) + ": " +
               std::to_string(p.piece().triangles.size()) + " triangles>";
      });

  py::class_<Result, Shared>(m, "Result", "Everything one decomposition computed.")
      .def_property_readonly("counts", &counts, "{'pieces': .., 'surface': .., 'internal': ..}")
      .def_property_readonly("pieces",
                             [](const Shared& r) {
                               std::vector<PyPiece> out;
                               for (std::size_t i = 0; i < r->pieces.size(); ++i)
                                 out.push_back({r, i});
                               return out;
                             })
      .def_property_readonly("warnings", [](const Result& r) { return r.warnings; })
      .def_property_readonly("timings_ms", [](const Result& r) { return r.timingsMs; })
      .def("report", &Result::report, py::arg("timings") = true,
           "The report.json content as a JSON string")
      .def("write", &write, py::arg("outdir"), py::kw_only(), py::arg("format") = "obj",
           py::arg("explode") = 0.3, py::arg("timings") = true, py::arg("preview") = false,
           py::arg("orient") = false,
           "Write the output folder (piece files, pieces.obj, exploded.obj, cuboids.obj, "
           "report.json; with a print plan pieces.3mf, print/piece_NNN.<format> and "
           "print/plate_NN.3mf, the piece files in print pose when orient), all or nothing. "
           "format: 'obj', 'stl', 'ply' or '3mf'.")
      .def_property_readonly("plan", &planSummary,
                             "The print plan's counts (pieces_before, pieces_after, lower_bound, "
                             "plates, proven_optimal, slivers, unfitting, mm_per_unit), or None "
                             "without a printer; the whole plan is in report()'s 'print'")
      .def("__repr__", [](const Result& r) {
        const Counts c = r.counts();
        return "<polyfab.Result " + std::to_string(c.pieces) + " pieces (" +
               std::to_string(c.surface) + " surface, " + std::to_string(c.internal) +
               " internal)>";
      });

  m.def(
      "decompose",
      [](const std::filesystem::path& model, const std::filesystem::path& polycube,
         const py::kwargs& kwargs) {
        const Options o = keywords(kwargs).options();
        vdbcore::MeshPair pair;
        {
          py::gil_scoped_release release;
          pair = readPair(model, polycube);
        }
        return run(std::move(pair), o);
      },
      py::arg("model"), py::arg("polycube"),
      (std::string("Decompose a model through its polycube map, both read from files (OBJ, OFF, "
                   "PLY, .mesh, .vtk). ") +
       kKeywordDoc)
          .c_str());

  m.def(
      "decompose_arrays",
      [](const py::array_t<double, py::array::forcecast>& modelVertices,
         const py::array_t<double, py::array::forcecast>& polycubeVertices,
         const std::optional<py::array_t<long long, py::array::forcecast>>& triangles,
         const std::optional<py::array_t<long long, py::array::forcecast>>& tets,
         const py::kwargs& kwargs) {
        const Options o = keywords(kwargs).options();
        if (triangles.has_value() == tets.has_value())
          throw InputError("", 0, "give exactly one of triangles and tets",
                           "triangles (m, 3) for a surface pair, tets (m, 4) for a volume pair");
        io::Mesh model, polycube;
        model.points = points(modelVertices, "model_vertices");
        polycube.points = points(polycubeVertices, "polycube_vertices");
        if (triangles) {
          model.faces = rowsOf(*triangles, 3, "triangles");
          polycube.faces = model.faces;
        } else {
          for (const auto& t : rowsOf(*tets, 4, "tets"))
            model.tets.push_back({t[0], t[1], t[2], t[3]});
          polycube.tets = model.tets;
        }
        vdbcore::MeshPair pair;
        {
          py::gil_scoped_release release;
          pair = vdbcore::makePair(model, polycube);
        }
        return run(std::move(pair), o);
      },
      py::arg("model_vertices"), py::arg("polycube_vertices"), py::arg("triangles") = py::none(),
      py::arg("tets") = py::none(),
      (std::string("Decompose a pair given as arrays: vertices (n, 3) of the model and of its "
                   "polycube, and their shared triangles (m, 3) or tetrahedra (m, 4). ") +
       kKeywordDoc)
          .c_str());

  m.def(
      "decompose_mesh",
      [](const std::filesystem::path& model, const py::kwargs& kwargs) {
        const Options o = keywords(kwargs).options();
        py::gil_scoped_release release;
        return std::make_shared<Result>(polyfab::decomposeMesh(model, o));
      },
      py::arg("model"),
      (std::string("Decompose a bare closed mesh (OBJ, STL, PLY, OFF, or a tet mesh's boundary) "
                   "through a voxel polycube polyfab builds itself: flat, exact cuts. ") +
       kKeywordDoc)
          .c_str());

  m.def(
      "decompose_mesh_arrays",
      [](const py::array_t<double, py::array::forcecast>& vertices,
         const py::array_t<long long, py::array::forcecast>& triangles, const py::kwargs& kwargs) {
        const Options o = keywords(kwargs).options();
        io::TriMesh mesh;
        mesh.points = points(vertices, "vertices");
        // Indices past the vertices are refused by the facade (the surface check, the repair).
        for (const auto& t : rowsOf(triangles, 3, "triangles"))
          mesh.triangles.push_back({t[0], t[1], t[2]});
        return runMesh(std::move(mesh), o, "arrays");
      },
      py::arg("vertices"), py::arg("triangles"),
      (std::string("Decompose a bare closed mesh given as vertices (n, 3) and triangles (m, 3). ") +
       kKeywordDoc)
          .c_str());
}

}  // namespace polyfab::python

PYBIND11_MODULE(polyfab, m) { polyfab::python::bind(m); }

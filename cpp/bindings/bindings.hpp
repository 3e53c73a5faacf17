#pragma once
// Shared declarations and helpers of the riskplan._core binding files (one per C++ module, each
// binding its namespace into the submodule of the same name: riskplan._core.mdp, .ppddl, .mapping,
// .motion, .sim).
//
// Registration runs in two phases (module.cpp): declare_<module> registers every class and enum of
// every module, define_<module> then adds constructors, methods, properties and functions. pybind11
// writes a signature when the function is defined, naming each argument and result by its Python
// type only if that type is registered by then; declaring everything first keeps C++ names out.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <array>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace riskplan::bindings {

namespace py = pybind11;

void declare_mdp(py::module_& m);
void declare_ppddl(py::module_& m);
void declare_mapping(py::module_& m);
void declare_motion(py::module_& m);
void declare_sim(py::module_& m);
void define_mdp(py::module_& m);
void define_ppddl(py::module_& m);
void define_mapping(py::module_& m);
void define_motion(py::module_& m);
void define_sim(py::module_& m);

/// The class that phase 1 registered as `name` in `m` (the template arguments must match).
template <typename... Ts>
py::class_<Ts...> registered(const py::module_& m, const char* name) {
  return py::class_<Ts...>(m.attr(name));
}

/// Single positions cross as 3-tuples (m).
using Vec3 = std::array<double, 3>;
inline Eigen::Vector3d vec(const Vec3& a) { return {a[0], a[1], a[2]}; }
inline Vec3 arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// Point sets come in as float64 arrays; other dtypes and layouts are converted once.
using InArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A (rows, Cols) view of a C-contiguous float64 array; ValueError naming `what` otherwise.
template <int Cols>
Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Cols, Eigen::RowMajor>> matrix(const InArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != Cols) {
    std::string shape;
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error(std::string(what) + ": expected an (N, " + std::to_string(Cols) + ") array, got shape (" +
                          shape + (a.ndim() == 1 ? ",)" : ")"));
  }
  return {a.data(), a.shape(0), Cols};
}

/// C-order strides of `shape` for items of `itemsize` bytes.
inline std::vector<py::ssize_t> c_strides(const std::vector<py::ssize_t>& shape, py::ssize_t itemsize) {
  std::vector<py::ssize_t> strides(shape.size());
  for (std::size_t i = shape.size(); i-- > 0;) {
    strides[i] = itemsize;
    itemsize *= shape[i];
  }
  return strides;
}

/// A read-only NumPy view of `data` (C order) owned by the Python object `owner`: no copy, and the
/// owner stays alive as long as the view. T may differ from the stored type when they share a layout
/// (bool over uint8).
template <typename T>
py::array_t<T> readonly_view(const std::vector<py::ssize_t>& shape, const void* data, py::handle owner) {
  py::array_t<T> a(shape, c_strides(shape, sizeof(T)), static_cast<const T*>(data), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// Moves a buffer into a NumPy array that owns it (no copy on the way out).
template <typename T>
py::array_t<T> adopt(std::vector<T>&& v, const std::vector<py::ssize_t>& shape) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, heap->data(), owner);
}
template <typename T>
py::array_t<T> adopt(std::vector<T>&& v) {
  const auto n = static_cast<py::ssize_t>(v.size());
  return adopt(std::move(v), {n});
}
template <int Cols>
py::array_t<double> adopt(Eigen::Matrix<double, Eigen::Dynamic, Cols, Eigen::RowMajor>&& m) {
  using M = Eigen::Matrix<double, Eigen::Dynamic, Cols, Eigen::RowMajor>;
  auto* heap = new M(std::move(m));
  py::capsule owner(heap, [](void* p) { delete static_cast<M*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(heap->rows()), static_cast<py::ssize_t>(Cols)}, heap->data(), owner);
}

/// A stop check for long C++ loops that run with the GIL released: it takes the GIL and lets a
/// pending signal's Python handler run (Ctrl-C raises KeyboardInterrupt), rethrown as
/// py::error_already_set so that the loop ends and Python sees the handler's exception.
inline std::function<void()> signal_check() {
  return [] {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  };
}

/// signal_check() when called (with the GIL) on Python's main thread, the only one whose signal
/// handlers run; else null, since a check from another thread would take the GIL for nothing.
inline std::function<void()> main_thread_signal_check() {
  const auto main_ident = py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
  if (PyThread_get_thread_ident() != main_ident) return nullptr;
  return signal_check();
}

/// A progress callback: None from and to Python when there is none.
template <typename Progress>
using Callback = std::function<void(const Progress&)>;
template <typename Options, typename Progress>
std::optional<Callback<Progress>> progress_get(const Options& o) {
  if (!o.progress) return std::nullopt;
  return o.progress;
}
template <typename Options, typename Progress>
void progress_set(Options& o, const std::optional<Callback<Progress>>& f) {
  o.progress = f ? *f : nullptr;
}

/// One entry of a NumPy-style Parameters section.
struct Param {
  const char* name;
  const char* type;
  const char* text;
};
/// A NumPy-style docstring: `summary`, the Parameters section, and the Returns and Raises sections
/// when given (their bodies as written: "type\n    text" lines).
std::string numpy_doc(const std::string& summary, std::initializer_list<Param> params, const std::string& returns = "",
                      const std::string& raises = "");

/// "Name(field=value, ...)" over the read-write properties of `self`'s type in definition order:
/// the repr of an options struct, which follows its fields as they are added.
std::string fields_repr(py::handle self);
/// `x` to `digits` significant digits, as Python's format "g" writes it ("543.6", "1e-09", "inf").
std::string num(double x, int digits = 6);
/// The Python repr of a string ('P1').
std::string quoted(const std::string& s);
/// "True" / "False".
inline const char* boolean(bool b) { return b ? "True" : "False"; }

/// Sets the attributes of `obj` from kwargs; TypeError for an unknown name.
inline void apply_kwargs(py::object obj, const py::kwargs& kwargs, const char* type) {
  for (auto item : kwargs) {
    const std::string key = py::str(item.first);
    if (!py::hasattr(obj, key.c_str()) || key.rfind('_', 0) == 0)
      throw py::type_error(std::string(type) + ": unexpected keyword argument '" + key + "'");
    obj.attr(key.c_str()) = item.second;
  }
}

/// A default-constructed T (a bound struct) with fields set by name from kwargs.
template <typename T>
T from_kwargs(const py::kwargs& kwargs, const char* type) {
  py::object o = py::cast(T{});
  apply_kwargs(o, kwargs, type);
  return o.cast<T>();
}
/// Gives an exception type registered with py::exception its docstring.
void set_doc(py::handle type, const char* doc);

}  // namespace riskplan::bindings

// fmt's compiled part, built once for the static executables (CMakeLists.txt, UAVMPC_STATIC_DEPS).
// Debian ships libfmt only as a shared library; the alternative, FMT_HEADER_ONLY, compiles
// fmt/format-inl.h (the float formatter's tables, the locale and buffer code) into every file
// that includes fmt/format.h: about 6 s of -O3 compile time each, in ~40 files. Here it is
// compiled once, with the explicit instantiations of the templates that fmt/format.h declares
// but, outside header-only mode, does not define (the float-to-decimal conversion for float and
// double, the locale helpers for char and wchar_t, the buffer append and the type-erased
// vformat_to). The other files see the ordinary declarations of fmt/format.h.
#include <fmt/format-inl.h>

FMT_BEGIN_NAMESPACE
namespace detail {
template FMT_API auto dragonbox::to_decimal(float x) noexcept -> dragonbox::decimal_fp<float>;
template FMT_API auto dragonbox::to_decimal(double x) noexcept -> dragonbox::decimal_fp<double>;
template FMT_API locale_ref::locale_ref(const std::locale& loc);
template FMT_API auto locale_ref::get<std::locale>() const -> std::locale;
template FMT_API auto thousands_sep_impl(locale_ref) -> thousands_sep_result<char>;
template FMT_API auto thousands_sep_impl(locale_ref) -> thousands_sep_result<wchar_t>;
template FMT_API auto decimal_point_impl(locale_ref) -> char;
template FMT_API auto decimal_point_impl(locale_ref) -> wchar_t;
template FMT_API void buffer<char>::append(const char*, const char*);
template FMT_API void buffer<wchar_t>::append(const wchar_t*, const wchar_t*);
template FMT_API void vformat_to(buffer<char>&, string_view, basic_format_args<FMT_BUFFER_CONTEXT(char)>, locale_ref);
}  // namespace detail
FMT_END_NAMESPACE

// placeholder.cpp: keeps the library non-empty until its first module lands.
namespace spmscan {}

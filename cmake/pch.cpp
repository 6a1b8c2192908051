// The precompiled header's own translation unit (cmake/pch.hpp is its whole content).

#pragma once
// A non-owning reference to a callable: what std::function would be without the
// allocation. Used where a callback is only called during the call that receives it
// (parallel_for, Window::draw), so per-frame code allocates nothing. Pass callable
// objects (lambdas); a plain function name does not bind (wrap it in a lambda).
#include <memory>
#include <type_traits>
#include <utility>

namespace cave {

template <class Signature>
class FunctionRef;

template <class R, class... Args>
class FunctionRef<R(Args...)> {
public:
    template <class F>
    requires(!std::is_same_v<std::remove_cvref_t<F>, FunctionRef> && std::is_invocable_r_v<R, F&, Args...>) FunctionRef(F&& f)
    noexcept  // NOLINT(google-explicit-constructor): used like a function parameter
        : object_(const_cast<void*>(static_cast<const void*>(std::addressof(f)))),
          call_([](void* object, Args... args) -> R { return (*static_cast<std::remove_reference_t<F>*>(object))(std::forward<Args>(args)...); }) {}

    R operator()(Args... args) const { return call_(object_, std::forward<Args>(args)...); }

private:
    void* object_;
    R (*call_)(void*, Args...);
};

}  // namespace cave

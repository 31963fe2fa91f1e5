// Error values of the public API: a failure a user can cause comes back as a message saying what was wrong and
// where, never as a crash or a partial result.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <variant>

namespace nlbt {

// Where a failure comes from decides the CLI's exit code: bad input is 2, runtime trouble is 1.
enum class ErrorKind {
    InvalidInput,  // a file, parameter or scene the user handed us is wrong
    Runtime,       // the environment failed: no driver, out of memory, I/O error while writing
};

struct Error {
    ErrorKind kind = ErrorKind::InvalidInput;
    std::string message;  // one line: what was wrong and where

    static Error invalid(std::string msg) { return {ErrorKind::InvalidInput, std::move(msg)}; }
    static Error runtime(std::string msg) { return {ErrorKind::Runtime, std::move(msg)}; }
};

// A value or an Error. Deliberately small: has_value / value / error, like std::expected (C++23).
template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : state_(std::move(value)) {}
    Result(Error error) : state_(std::move(error)) {}

    bool has_value() const { return state_.index() == 0; }
    explicit operator bool() const { return has_value(); }

    T& value() & { return std::get<0>(state_); }
    const T& value() const& { return std::get<0>(state_); }
    T&& value() && { return std::get<0>(std::move(state_)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }

    const Error& error() const { return std::get<1>(state_); }

private:
    std::variant<T, Error> state_;
};

// Driver and validation-layer messages (and the library's notes), handed to the application as they come, on the
// thread that made the call that caused them. The tests count them: their suite expects none.
enum class MessageSeverity { Info, Warning, Error };
using MessageCallback = std::function<void(MessageSeverity, const std::string&)>;

// Result<void>: success or an Error.
struct Ok {};
using Status = Result<Ok>;
inline Status ok() {
    return Ok{};
}

}  // namespace nlbt

// error.h - the native core reports failures by throwing tc::Error; the C API
// layer turns it into a status and a thread-local message. Nothing else
// crosses the ABI.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "tearcloth.h"

namespace tc {

class Error : public std::runtime_error {
public:
    Error(tc_status status, const std::string& message) : std::runtime_error(message), status_(status) {}
    tc_status status() const { return status_; }

private:
    tc_status status_;
};

[[noreturn]] inline void fail(tc_status status, const std::string& message) { throw Error(status, message); }

}  // namespace tc

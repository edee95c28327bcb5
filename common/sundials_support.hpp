// Small RAII helpers for SUNDIALS objects and the check that every SUNDIALS call succeeded.
#pragma once

#include "common/error.hpp"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <string>

namespace nvs {

inline void check_sundials(int flag, const char* call) {
  if (flag < 0) throw SolverError(std::string(call) + " failed with flag " + std::to_string(flag));
}

template <class T>
T* check_created(T* object, const char* call) {
  if (object == nullptr) throw SolverError(std::string(call) + " returned NULL (out of memory?)");
  return object;
}

class SundialsContext {
 public:
  SundialsContext() { check_sundials(SUNContext_Create(nullptr, &context_), "SUNContext_Create"); }
  ~SundialsContext() { SUNContext_Free(&context_); }
  SundialsContext(const SundialsContext&) = delete;
  SundialsContext& operator=(const SundialsContext&) = delete;
  SUNContext get() const { return context_; }

 private:
  SUNContext context_ = nullptr;
};

class SerialVector {
 public:
  SerialVector() = default;
  SerialVector(std::size_t n, SUNContext context)
      : vector_(check_created(N_VNew_Serial(static_cast<sunindextype>(n), context), "N_VNew_Serial")) {}
  ~SerialVector() {
    if (vector_) N_VDestroy(vector_);
  }
  SerialVector(SerialVector&& other) noexcept : vector_(other.vector_) { other.vector_ = nullptr; }
  SerialVector& operator=(SerialVector&& other) noexcept {
    std::swap(vector_, other.vector_);
    return *this;
  }
  N_Vector get() const { return vector_; }
  double* data() const { return N_VGetArrayPointer(vector_); }

 private:
  N_Vector vector_ = nullptr;
};

}  // namespace nvs

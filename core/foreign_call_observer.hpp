// Lets a caller see when algo code hands control to OpenCV. The memory test
// uses it to count OpenCV's own heap calls apart from the project's; flight
// builds pass nothing. Injected, not global, so algo stays pure.
#pragma once

namespace loom {

class ForeignCallObserver {
 public:
  virtual ~ForeignCallObserver() = default;
  virtual void enter() = 0;
  virtual void leave() = 0;
};

class ForeignCallScope {
 public:
  explicit ForeignCallScope(ForeignCallObserver* observer) : observer_(observer) {
    if (observer_ != nullptr) observer_->enter();
  }
  ~ForeignCallScope() {
    if (observer_ != nullptr) observer_->leave();
  }
  ForeignCallScope(const ForeignCallScope&) = delete;
  ForeignCallScope& operator=(const ForeignCallScope&) = delete;

 private:
  ForeignCallObserver* observer_;
};

}  // namespace loom

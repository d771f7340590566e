/* Capturing FMI 2.0 logger for the fmi2-cs tests (C, because the logger is variadic). */
#include <stdarg.h>
#include <stdio.h>

typedef void *fmi2ComponentEnvironment;
typedef const char *fmi2String;
typedef unsigned int fmi2Status;

extern void fmi2cs_test_log_sink(fmi2ComponentEnvironment env, fmi2String instance,
                                 fmi2Status status, fmi2String category, const char *msg);

void fmi2cs_test_logger(fmi2ComponentEnvironment env, fmi2String instance,
                        fmi2Status status, fmi2String category, fmi2String message, ...) {
  char buf[4096];
  va_list args;
  va_start(args, message);
  vsnprintf(buf, sizeof buf, message, args);
  va_end(args);
  fmi2cs_test_log_sink(env, instance, status, category, buf);
}

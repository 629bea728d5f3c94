/* LD_PRELOAD shim for user-mode Linux 6.1-6.12 on hosts whose XSAVE area is larger than UML sizes
 * its buffer (CPUs with AMX: 11008 bytes, UML passes 2696). The host kernel's
 * PTRACE_SETREGSET NT_X86_XSTATE accepts only the full size and fails with EFAULT otherwise, so every
 * guest process dies ("ptrace set fp regs failed"). Here a short SETREGSET reads the full state with
 * GETREGSET, lays the bytes UML supplied over its start and writes the full size back: UML's bytes
 * cover the legacy area, the XSAVE header and every component but AMX's tiles, which the guest
 * cannot use. Upstream fixed this in 6.13 ("um: switch to regset API and depend on XSTATE").
 * Build: cc -shared -fPIC -O2 -o xstate-shim.so xstate-shim.c -ldl   (scripts/uml-setup.sh does) */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/uio.h>

#define GETREGSET 0x4204
#define SETREGSET 0x4205
#define NT_X86_XSTATE 0x202
#define MAX_XSTATE (64 * 1024)

typedef long (*ptrace_fn)(int, pid_t, void *, void *);
static unsigned long long full_sets;     /* short writes widened, for UML_SHIM_REPORT */

static void report(void) {
    const char *path = getenv("UML_SHIM_REPORT");
    if (path && full_sets) {
        FILE *f = fopen(path, "a");
        if (f) { fprintf(f, "xstate-shim: %llu short SETREGSETs widened\n", full_sets); fclose(f); }
    }
}

long ptrace(int request, ...) {
    static ptrace_fn real;
    static char full[MAX_XSTATE];
    va_list ap;
    va_start(ap, request);
    pid_t pid = va_arg(ap, pid_t);
    void *addr = va_arg(ap, void *);
    void *data = va_arg(ap, void *);
    va_end(ap);
    if (!real) {
        real = (ptrace_fn)dlsym(RTLD_NEXT, "ptrace");
        atexit(report);
    }
    if (request == SETREGSET && (long)addr == NT_X86_XSTATE && data) {
        struct iovec *iov = data;
        struct iovec got = {full, sizeof full};
        if (real(GETREGSET, pid, addr, &got) == 0 && got.iov_len > iov->iov_len) {
            memcpy(full, iov->iov_base, iov->iov_len);
            struct iovec put = {full, got.iov_len};
            long r = real(SETREGSET, pid, addr, &put);
            if (r == 0) full_sets++;
            return r;
        }
    }
    return real(request, pid, addr, data);
}

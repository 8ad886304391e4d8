// test_interop.cpp - render targets in real graphics buffers, read back by the
// graphics API that owns them: an OpenGL buffer object in a headless EGL
// context, and a Vulkan buffer whose device-local memory is exported as an
// opaque file descriptor. After adding, after steps, after a cut that adds
// vertices and with a second layout, every written byte equals what
// tc_cloth_read_positions and tc_cloth_read_normals copy out (bit for bit:
// the same arithmetic), and every byte the layout does not name keeps the
// pattern it was filled with. Needs a CUDA device and the EGL and Vulkan
// drivers, all loaded at run time: where one is missing the case prints
// SKIPPED and checks nothing.
#define CATCH_CONFIG_MAIN
#include "capi_test_util.h"

#include <cuda_runtime.h>
#include <dlfcn.h>

#define EGL_EGL_PROTOTYPES 0
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>
#define VK_NO_PROTOTYPES
#include <vulkan/vulkan.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

using namespace tct;

namespace {

const unsigned char kFill = 0xA7;  // the pattern of bytes no layout names

// A CUDA context and a cloth in motion (pinned at two corners, so it swings
// and sags), or the reason there is none.
struct Scene {
    tc_context* ctx = nullptr;
    tc_cloth* cloth = nullptr;
    std::string why;
    Scene() {
        tc_context_desc d;
        tc_context_desc_default(&d);
        d.backend = TC_BACKEND_CUDA;
        if (tc_context_create(&d, &ctx) != TC_OK) {
            why = "no CUDA context: " + last_error();
            return;
        }
        cloth = make_grid(ctx, horizontal_grid(1.0f, 1.0f, 16));
        const float a[3] = {-0.5f, 1.0f, 0.5f}, b[3] = {0.5f, 1.0f, 0.5f};
        TC_REQUIRE_OK(tc_cloth_pin(cloth, 0, a));
        TC_REQUIRE_OK(tc_cloth_pin(cloth, 16, b));
    }
    ~Scene() { tc_context_destroy(ctx); }
    void cut_across() {
        const float knife[6] = {-0.8f, 0.0f, 0.02f, 0.8f, 0.0f, 0.02f};
        const float blade[3] = {0.0f, 3.0f, 0.0f};
        uint32_t cut = 0;
        const uint32_t before = vertex_count(cloth);
        TC_REQUIRE_OK(tc_cloth_cut(cloth, knife, 2, blade, &cut));
        REQUIRE(cut > 0u);
        REQUIRE(vertex_count(cloth) > before);
    }
};

// A layout as the library reads it, for the checks.
struct Layout {
    uint64_t offset = 0;  // where vertex 0 starts in the bytes read back
    uint32_t capacity = 0, stride = 24, pos = 0, nrm = 12;
};

// The bytes a target should hold: the fill pattern, with the first
// min(V, capacity) vertices' attributes from the read functions.
std::vector<unsigned char> expected_bytes(tc_cloth* c, const Layout& l, size_t total) {
    std::vector<unsigned char> e(total, kFill);
    const std::vector<float> x = positions(c), n = normals(c);
    const uint32_t V = vertex_count(c), count = V < l.capacity ? V : l.capacity;
    for (uint32_t i = 0; i < count; ++i) {
        unsigned char* v = e.data() + l.offset + size_t(i) * l.stride;
        if (l.pos != TC_RENDER_NO_ATTRIBUTE) std::memcpy(v + l.pos, &x[3 * i], 12);
        if (l.nrm != TC_RENDER_NO_ATTRIBUTE) std::memcpy(v + l.nrm, &n[3 * i], 12);
    }
    return e;
}

void check_bytes(const std::vector<unsigned char>& got, const std::vector<unsigned char>& want, const char* what) {
    INFO(what);
    REQUIRE(got.size() == want.size());
    size_t first = got.size(), wrong = 0;
    for (size_t k = 0; k < got.size(); ++k)
        if (got[k] != want[k]) {
            if (first == got.size()) first = k;
            ++wrong;
        }
    INFO(wrong << " bytes differ, the first at byte " << first);
    CHECK(wrong == 0u);
}

tc_render_target_desc target_desc(tc_render_target_kind kind, const Layout& l) {
    tc_render_target_desc d;
    tc_render_target_desc_init(&d, sizeof d);
    d.kind = kind;
    d.capacity_vertices = l.capacity;
    d.stride_bytes = l.stride;
    d.positions_offset_bytes = l.pos;
    d.normals_offset_bytes = l.nrm;
    d.memory_offset = l.offset;
    return d;
}

// ------------------------------------------------------------------ OpenGL

// A headless OpenGL context through EGL's device platform, current on this
// thread while the object lives.
struct Egl {
    void* lib = nullptr;
    EGLDisplay dpy = EGL_NO_DISPLAY;
    EGLContext ctx = EGL_NO_CONTEXT;
    EGLSurface surface = EGL_NO_SURFACE;
    std::string why;
    PFNEGLGETPROCADDRESSPROC getProcAddress = nullptr;
    PFNEGLMAKECURRENTPROC makeCurrent = nullptr;
    PFNEGLDESTROYCONTEXTPROC destroyContext = nullptr;
    PFNEGLDESTROYSURFACEPROC destroySurface = nullptr;
    PFNEGLTERMINATEPROC terminate = nullptr;
    PFNGLGENBUFFERSPROC glGenBuffers = nullptr;
    PFNGLBINDBUFFERPROC glBindBuffer = nullptr;
    PFNGLBUFFERDATAPROC glBufferData = nullptr;
    PFNGLBUFFERSUBDATAPROC glBufferSubData = nullptr;
    PFNGLGETBUFFERSUBDATAPROC glGetBufferSubData = nullptr;
    PFNGLDELETEBUFFERSPROC glDeleteBuffers = nullptr;
    PFNGLGETERRORPROC glGetError = nullptr;

    Egl() {
        lib = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
        if (!lib) {
            why = "libEGL.so.1 not found";
            return;
        }
        getProcAddress = reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(dlsym(lib, "eglGetProcAddress"));
        if (!getProcAddress) {
            why = "no eglGetProcAddress";
            return;
        }
        // EGL's own functions from the library (eglGetProcAddress need not
        // return core ones before EGL 1.5), OpenGL's through eglGetProcAddress
        const auto get = [&](auto& f, const char* name) {
            void* p = dlsym(lib, name);
            f = reinterpret_cast<std::remove_reference_t<decltype(f)>>(p ? p : reinterpret_cast<void*>(getProcAddress(name)));
            if (!f && why.empty()) why = std::string("no ") + name;
        };
        PFNEGLINITIALIZEPROC initialize;
        PFNEGLBINDAPIPROC bindApi;
        PFNEGLCHOOSECONFIGPROC chooseConfig;
        PFNEGLCREATECONTEXTPROC createContext;
        PFNEGLCREATEPBUFFERSURFACEPROC createPbuffer;
        PFNEGLGETDISPLAYPROC getDisplay;
        get(initialize, "eglInitialize");
        get(bindApi, "eglBindAPI");
        get(chooseConfig, "eglChooseConfig");
        get(createContext, "eglCreateContext");
        get(createPbuffer, "eglCreatePbufferSurface");
        get(getDisplay, "eglGetDisplay");
        get(makeCurrent, "eglMakeCurrent");
        get(destroyContext, "eglDestroyContext");
        get(destroySurface, "eglDestroySurface");
        get(terminate, "eglTerminate");
        if (!why.empty()) return;
        // the GPU without a window system: EGL_EXT_platform_device
        auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(getProcAddress("eglQueryDevicesEXT"));
        auto platformDisplay =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(getProcAddress("eglGetPlatformDisplayEXT"));
        EGLint major = 0, minor = 0;
        if (queryDevices && platformDisplay) {
            EGLDeviceEXT devices[16];
            EGLint n = 0;
            if (queryDevices(16, devices, &n))
                for (EGLint k = 0; k < n && dpy == EGL_NO_DISPLAY; ++k) {
                    EGLDisplay d = platformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[k], nullptr);
                    if (d != EGL_NO_DISPLAY && initialize(d, &major, &minor)) dpy = d;
                }
        }
        if (dpy == EGL_NO_DISPLAY) {
            EGLDisplay d = getDisplay(EGL_DEFAULT_DISPLAY);
            if (d != EGL_NO_DISPLAY && initialize(d, &major, &minor)) dpy = d;
        }
        if (dpy == EGL_NO_DISPLAY) {
            why = "no EGL display could be initialized";
            return;
        }
        const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                         EGL_NONE};
        EGLConfig config;
        EGLint configs = 0;
        if (!bindApi(EGL_OPENGL_API) || !chooseConfig(dpy, config_attribs, &config, 1, &configs) || configs < 1) {
            why = "no EGL config for desktop OpenGL with a pbuffer";
            return;
        }
        const EGLint pbuffer_attribs[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
        surface = createPbuffer(dpy, config, pbuffer_attribs);
        ctx = createContext(dpy, config, EGL_NO_CONTEXT, nullptr);
        if (surface == EGL_NO_SURFACE || ctx == EGL_NO_CONTEXT || !makeCurrent(dpy, surface, surface, ctx)) {
            why = "no current OpenGL context";
            return;
        }
        get(glGenBuffers, "glGenBuffers");
        get(glBindBuffer, "glBindBuffer");
        get(glBufferData, "glBufferData");
        get(glBufferSubData, "glBufferSubData");
        get(glGetBufferSubData, "glGetBufferSubData");
        get(glDeleteBuffers, "glDeleteBuffers");
        get(glGetError, "glGetError");
    }
    ~Egl() {
        if (dpy != EGL_NO_DISPLAY) {
            makeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            if (ctx != EGL_NO_CONTEXT) destroyContext(dpy, ctx);
            if (surface != EGL_NO_SURFACE) destroySurface(dpy, surface);
            terminate(dpy);
        }
    }
    // A buffer object of `bytes`, every byte kFill.
    GLuint buffer(size_t bytes) {
        GLuint b = 0;
        glGenBuffers(1, &b);
        glBindBuffer(GL_ARRAY_BUFFER, b);
        const std::vector<unsigned char> fill(bytes, kFill);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), fill.data(), GL_DYNAMIC_DRAW);
        glBindBuffer(GL_ARRAY_BUFFER, 0);
        REQUIRE(glGetError() == GL_NO_ERROR);
        return b;
    }
    // Every byte of b set to kFill again, as a renderer might reuse it.
    void clobber(GLuint b, size_t bytes) {
        const std::vector<unsigned char> fill(bytes, kFill);
        glBindBuffer(GL_ARRAY_BUFFER, b);
        glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), fill.data());
        glBindBuffer(GL_ARRAY_BUFFER, 0);
        REQUIRE(glGetError() == GL_NO_ERROR);
    }
    std::vector<unsigned char> read(GLuint b, size_t bytes) {
        std::vector<unsigned char> out(bytes, 0);
        glBindBuffer(GL_ARRAY_BUFFER, b);
        glGetBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), out.data());
        glBindBuffer(GL_ARRAY_BUFFER, 0);
        REQUIRE(glGetError() == GL_NO_ERROR);
        return out;
    }
};

// ------------------------------------------------------------------ Vulkan

// A Vulkan device on the GPU that CUDA device 0 is (matched by UUID), with a
// queue for copies.
struct Vk {
    void* lib = nullptr;
    std::string why;
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice phys = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t family = 0;
    VkCommandPool pool = VK_NULL_HANDLE;
    PFN_vkGetInstanceProcAddr gipa = nullptr;
    PFN_vkGetDeviceProcAddr gdpa = nullptr;
    PFN_vkDestroyInstance vkDestroyInstance = nullptr;
    PFN_vkGetPhysicalDeviceMemoryProperties vkGetPhysicalDeviceMemoryProperties = nullptr;
    PFN_vkDestroyDevice vkDestroyDevice = nullptr;
    PFN_vkCreateBuffer vkCreateBuffer = nullptr;
    PFN_vkDestroyBuffer vkDestroyBuffer = nullptr;
    PFN_vkGetBufferMemoryRequirements vkGetBufferMemoryRequirements = nullptr;
    PFN_vkAllocateMemory vkAllocateMemory = nullptr;
    PFN_vkFreeMemory vkFreeMemory = nullptr;
    PFN_vkBindBufferMemory vkBindBufferMemory = nullptr;
    PFN_vkMapMemory vkMapMemory = nullptr;
    PFN_vkUnmapMemory vkUnmapMemory = nullptr;
    PFN_vkGetMemoryFdKHR vkGetMemoryFdKHR = nullptr;
    PFN_vkCreateCommandPool vkCreateCommandPool = nullptr;
    PFN_vkDestroyCommandPool vkDestroyCommandPool = nullptr;
    PFN_vkAllocateCommandBuffers vkAllocateCommandBuffers = nullptr;
    PFN_vkFreeCommandBuffers vkFreeCommandBuffers = nullptr;
    PFN_vkBeginCommandBuffer vkBeginCommandBuffer = nullptr;
    PFN_vkEndCommandBuffer vkEndCommandBuffer = nullptr;
    PFN_vkCmdCopyBuffer vkCmdCopyBuffer = nullptr;
    PFN_vkCmdFillBuffer vkCmdFillBuffer = nullptr;
    PFN_vkQueueSubmit vkQueueSubmit = nullptr;
    PFN_vkQueueWaitIdle vkQueueWaitIdle = nullptr;

    Vk() {
        lib = dlopen("libvulkan.so.1", RTLD_NOW | RTLD_LOCAL);
        if (!lib) {
            why = "libvulkan.so.1 not found";
            return;
        }
        gipa = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(lib, "vkGetInstanceProcAddr"));
        if (!gipa) {
            why = "no vkGetInstanceProcAddr in libvulkan.so.1";
            return;
        }
        auto createInstance = reinterpret_cast<PFN_vkCreateInstance>(gipa(nullptr, "vkCreateInstance"));
        VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
        app.pApplicationName = "tearcloth interop_tests";
        app.apiVersion = VK_API_VERSION_1_1;
        VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
        ici.pApplicationInfo = &app;
        if (!createInstance || createInstance(&ici, nullptr, &instance) != VK_SUCCESS) {
            why = "no Vulkan instance (is the NVIDIA ICD installed?)";
            return;
        }
        const auto inst = [&](auto& f, const char* name) {
            f = reinterpret_cast<std::remove_reference_t<decltype(f)>>(gipa(instance, name));
            if (!f && why.empty()) why = std::string("no ") + name;
        };
        vkDestroyInstance = reinterpret_cast<PFN_vkDestroyInstance>(gipa(instance, "vkDestroyInstance"));
        PFN_vkEnumeratePhysicalDevices enumerate;
        PFN_vkGetPhysicalDeviceProperties2 properties2;
        PFN_vkGetPhysicalDeviceQueueFamilyProperties families;
        PFN_vkCreateDevice createDevice;
        inst(enumerate, "vkEnumeratePhysicalDevices");
        inst(properties2, "vkGetPhysicalDeviceProperties2");
        inst(families, "vkGetPhysicalDeviceQueueFamilyProperties");
        inst(createDevice, "vkCreateDevice");
        inst(vkGetPhysicalDeviceMemoryProperties, "vkGetPhysicalDeviceMemoryProperties");
        inst(gdpa, "vkGetDeviceProcAddr");
        if (!why.empty()) return;
        cudaDeviceProp prop{};
        if (cudaGetDeviceProperties(&prop, 0) != cudaSuccess) {
            why = "no CUDA device 0";
            return;
        }
        uint32_t n = 0;
        enumerate(instance, &n, nullptr);
        std::vector<VkPhysicalDevice> all(n);
        enumerate(instance, &n, all.data());
        for (VkPhysicalDevice p : all) {
            VkPhysicalDeviceIDProperties id{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ID_PROPERTIES};
            VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
            p2.pNext = &id;
            properties2(p, &p2);
            if (std::memcmp(id.deviceUUID, prop.uuid.bytes, VK_UUID_SIZE) == 0) phys = p;
        }
        if (phys == VK_NULL_HANDLE) {
            why = "no Vulkan device is CUDA device 0";
            return;
        }
        uint32_t fc = 0;
        families(phys, &fc, nullptr);
        std::vector<VkQueueFamilyProperties> fam(fc);
        families(phys, &fc, fam.data());
        family = fc;
        for (uint32_t k = 0; k < fc && family == fc; ++k)
            if (fam[k].queueFlags & (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT | VK_QUEUE_TRANSFER_BIT)) family = k;
        const float priority = 1.0f;
        VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
        qci.queueFamilyIndex = family;
        qci.queueCount = 1;
        qci.pQueuePriorities = &priority;
        const char* extensions[] = {VK_KHR_EXTERNAL_MEMORY_FD_EXTENSION_NAME};
        VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
        dci.queueCreateInfoCount = 1;
        dci.pQueueCreateInfos = &qci;
        dci.enabledExtensionCount = 1;
        dci.ppEnabledExtensionNames = extensions;
        if (family == fc || createDevice(phys, &dci, nullptr, &device) != VK_SUCCESS) {
            why = "no Vulkan device with VK_KHR_external_memory_fd";
            return;
        }
        const auto dev = [&](auto& f, const char* name) {
            f = reinterpret_cast<std::remove_reference_t<decltype(f)>>(gdpa(device, name));
            if (!f && why.empty()) why = std::string("no ") + name;
        };
        PFN_vkGetDeviceQueue getQueue;
        dev(getQueue, "vkGetDeviceQueue");
        dev(vkDestroyDevice, "vkDestroyDevice");
        dev(vkCreateBuffer, "vkCreateBuffer");
        dev(vkDestroyBuffer, "vkDestroyBuffer");
        dev(vkGetBufferMemoryRequirements, "vkGetBufferMemoryRequirements");
        dev(vkAllocateMemory, "vkAllocateMemory");
        dev(vkFreeMemory, "vkFreeMemory");
        dev(vkBindBufferMemory, "vkBindBufferMemory");
        dev(vkMapMemory, "vkMapMemory");
        dev(vkUnmapMemory, "vkUnmapMemory");
        dev(vkGetMemoryFdKHR, "vkGetMemoryFdKHR");
        dev(vkCreateCommandPool, "vkCreateCommandPool");
        dev(vkDestroyCommandPool, "vkDestroyCommandPool");
        dev(vkAllocateCommandBuffers, "vkAllocateCommandBuffers");
        dev(vkFreeCommandBuffers, "vkFreeCommandBuffers");
        dev(vkBeginCommandBuffer, "vkBeginCommandBuffer");
        dev(vkEndCommandBuffer, "vkEndCommandBuffer");
        dev(vkCmdCopyBuffer, "vkCmdCopyBuffer");
        dev(vkCmdFillBuffer, "vkCmdFillBuffer");
        dev(vkQueueSubmit, "vkQueueSubmit");
        dev(vkQueueWaitIdle, "vkQueueWaitIdle");
        if (!why.empty()) return;
        getQueue(device, family, 0, &queue);
        VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pci.queueFamilyIndex = family;
        if (vkCreateCommandPool(device, &pci, nullptr, &pool) != VK_SUCCESS) why = "no command pool";
    }
    ~Vk() {
        if (pool) vkDestroyCommandPool(device, pool, nullptr);
        if (device) vkDestroyDevice(device, nullptr);
        if (instance && vkDestroyInstance) vkDestroyInstance(instance, nullptr);
    }

    uint32_t memory_type(uint32_t bits, VkMemoryPropertyFlags want) {
        VkPhysicalDeviceMemoryProperties mp;
        vkGetPhysicalDeviceMemoryProperties(phys, &mp);
        for (uint32_t k = 0; k < mp.memoryTypeCount; ++k)
            if ((bits & (1u << k)) && (mp.memoryTypes[k].propertyFlags & want) == want) return k;
        for (uint32_t k = 0; k < mp.memoryTypeCount; ++k)
            if (bits & (1u << k)) return k;
        FAIL("no memory type for the buffer");
        return 0;
    }

    struct Buffer {
        VkBuffer buffer = VK_NULL_HANDLE;
        VkDeviceMemory memory = VK_NULL_HANDLE;
        VkDeviceSize allocation = 0;
    };
    // A buffer of `bytes` in its own allocation; exportable (device-local,
    // opaque fd) or host-visible (the staging buffer for read-backs).
    Buffer buffer(VkDeviceSize bytes, bool exportable) {
        Buffer b;
        VkExternalMemoryBufferCreateInfo ext{VK_STRUCTURE_TYPE_EXTERNAL_MEMORY_BUFFER_CREATE_INFO};
        ext.handleTypes = VK_EXTERNAL_MEMORY_HANDLE_TYPE_OPAQUE_FD_BIT;
        VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
        bci.pNext = exportable ? &ext : nullptr;
        bci.size = bytes;
        bci.usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                    (exportable ? VK_BUFFER_USAGE_VERTEX_BUFFER_BIT : 0);
        bci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
        REQUIRE(vkCreateBuffer(device, &bci, nullptr, &b.buffer) == VK_SUCCESS);
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(device, b.buffer, &req);
        VkExportMemoryAllocateInfo export_info{VK_STRUCTURE_TYPE_EXPORT_MEMORY_ALLOCATE_INFO};
        export_info.handleTypes = VK_EXTERNAL_MEMORY_HANDLE_TYPE_OPAQUE_FD_BIT;
        VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        mai.pNext = exportable ? &export_info : nullptr;
        mai.allocationSize = req.size;
        mai.memoryTypeIndex = memory_type(req.memoryTypeBits, exportable ? VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT
                                                                         : VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                                                               VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
        REQUIRE(vkAllocateMemory(device, &mai, nullptr, &b.memory) == VK_SUCCESS);
        REQUIRE(vkBindBufferMemory(device, b.buffer, b.memory, 0) == VK_SUCCESS);
        b.allocation = req.size;
        return b;
    }
    void destroy(Buffer& b) {
        vkDestroyBuffer(device, b.buffer, nullptr);
        vkFreeMemory(device, b.memory, nullptr);
        b = Buffer{};
    }
    int export_fd(const Buffer& b) {
        VkMemoryGetFdInfoKHR info{VK_STRUCTURE_TYPE_MEMORY_GET_FD_INFO_KHR};
        info.memory = b.memory;
        info.handleType = VK_EXTERNAL_MEMORY_HANDLE_TYPE_OPAQUE_FD_BIT;
        int fd = -1;
        REQUIRE(vkGetMemoryFdKHR(device, &info, &fd) == VK_SUCCESS);
        return fd;
    }
    // Records one command buffer, submits it and waits for the queue.
    template <class F>
    void submit(const F& record) {
        VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        cai.commandPool = pool;
        cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        cai.commandBufferCount = 1;
        VkCommandBuffer cb;
        REQUIRE(vkAllocateCommandBuffers(device, &cai, &cb) == VK_SUCCESS);
        VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        vkBeginCommandBuffer(cb, &begin);
        record(cb);
        vkEndCommandBuffer(cb);
        VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        si.commandBufferCount = 1;
        si.pCommandBuffers = &cb;
        REQUIRE(vkQueueSubmit(queue, 1, &si, VK_NULL_HANDLE) == VK_SUCCESS);
        REQUIRE(vkQueueWaitIdle(queue) == VK_SUCCESS);
        vkFreeCommandBuffers(device, pool, 1, &cb);
    }
    // Every byte of b set to kFill, by the Vulkan queue.
    void fill(const Buffer& b, VkDeviceSize bytes) {
        uint32_t word;
        std::memset(&word, kFill, sizeof word);
        submit([&](VkCommandBuffer cb) { vkCmdFillBuffer(cb, b.buffer, 0, bytes, word); });
    }
    // b's first `bytes`, copied by the Vulkan queue into a host-visible buffer.
    std::vector<unsigned char> read(const Buffer& b, VkDeviceSize bytes) {
        Buffer staging = buffer(bytes, false);
        submit([&](VkCommandBuffer cb) {
            VkBufferCopy region{0, 0, bytes};
            vkCmdCopyBuffer(cb, b.buffer, staging.buffer, 1, &region);
        });
        void* p = nullptr;
        REQUIRE(vkMapMemory(device, staging.memory, 0, bytes, 0, &p) == VK_SUCCESS);
        std::vector<unsigned char> out(static_cast<unsigned char*>(p), static_cast<unsigned char*>(p) + bytes);
        vkUnmapMemory(device, staging.memory);
        destroy(staging);
        return out;
    }
};

void skipped(const std::string& why) {
    WARN("SKIPPED: " << why);
    std::printf("SKIPPED: %s\n", why.c_str());
}

}  // namespace

TEST_CASE("an OpenGL buffer holds the cloth after every step and cut", "[interop][gl]") {
    Scene s;
    if (!s.why.empty()) return skipped(s.why);
    Egl gl;
    if (!gl.why.empty()) return skipped("OpenGL through EGL: " + gl.why);

    const uint32_t V0 = vertex_count(s.cloth);
    Layout a;  // the default: position and normal interleaved, room for the cut's vertices
    a.capacity = V0 + 256;
    const size_t a_bytes = size_t(a.capacity) * 24 + 64;  // and a tail no vertex reaches
    const GLuint buf_a = gl.buffer(a_bytes);
    tc_render_target_desc d = target_desc(TC_RENDER_TARGET_GL_BUFFER, a);
    d.gl_buffer = buf_a;
    uint32_t id_a = 0;
    TC_REQUIRE_OK(tc_cloth_add_render_target(s.cloth, &d, &id_a));
    check_bytes(gl.read(buf_a, a_bytes), expected_bytes(s.cloth, a, a_bytes), "written on adding");
    for (int k = 0; k < 5; ++k) {
        step(s.cloth, 1);
        check_bytes(gl.read(buf_a, a_bytes), expected_bytes(s.cloth, a, a_bytes), "after a step");
    }
    s.cut_across();
    REQUIRE(vertex_count(s.cloth) <= a.capacity);
    check_bytes(gl.read(buf_a, a_bytes), expected_bytes(s.cloth, a, a_bytes), "after the cut");

    // a second layout: positions alone at byte 16 of 32, fewer vertices than the cloth has
    Layout b;
    b.capacity = 40;
    b.stride = 32;
    b.pos = 16;
    b.nrm = TC_RENDER_NO_ATTRIBUTE;
    const size_t b_bytes = size_t(b.capacity) * 32;
    const GLuint buf_b = gl.buffer(b_bytes);
    d = target_desc(TC_RENDER_TARGET_GL_BUFFER, b);
    d.gl_buffer = buf_b;
    uint32_t id_b = 0;
    TC_REQUIRE_OK(tc_cloth_add_render_target(s.cloth, &d, &id_b));
    CHECK(id_b != id_a);
    for (int k = 0; k < 3; ++k) {
        step(s.cloth, 1);
        check_bytes(gl.read(buf_a, a_bytes), expected_bytes(s.cloth, a, a_bytes), "target a after a step");
        check_bytes(gl.read(buf_b, b_bytes), expected_bytes(s.cloth, b, b_bytes), "target b after a step");
    }

    // removed: the buffer keeps its last frame; the other target goes on
    TC_REQUIRE_OK(tc_cloth_remove_render_target(s.cloth, id_a));
    TC_CHECK_FAILS(tc_cloth_remove_render_target(s.cloth, id_a), TC_ERROR_OUT_OF_RANGE);
    const std::vector<unsigned char> last = gl.read(buf_a, a_bytes);
    step(s.cloth, 2);
    check_bytes(gl.read(buf_a, a_bytes), last, "a removed target is not written");
    check_bytes(gl.read(buf_b, b_bytes), expected_bytes(s.cloth, b, b_bytes), "target b after the removal");
    // overwritten by the renderer, written again on request with no step
    gl.clobber(buf_b, b_bytes);
    TC_REQUIRE_OK(tc_cloth_write_render_targets(s.cloth));
    check_bytes(gl.read(buf_b, b_bytes), expected_bytes(s.cloth, b, b_bytes), "written on request");

    // a buffer too small for its layout is refused, and nothing changes
    const GLuint small = gl.buffer(100);
    d = target_desc(TC_RENDER_TARGET_GL_BUFFER, a);
    d.gl_buffer = small;
    uint32_t id = 0;
    TC_CHECK_FAILS_UNCHANGED(s.cloth, tc_cloth_add_render_target(s.cloth, &d, &id), TC_ERROR_CAPACITY_TOO_SMALL);
    // the cloth is destroyed with target b still registered, its context current
    tc_cloth_destroy(s.cloth);
    s.cloth = nullptr;
    const GLuint bufs[3] = {buf_a, buf_b, small};
    gl.glDeleteBuffers(3, bufs);
}

TEST_CASE("Vulkan memory exported as a file descriptor holds the cloth after every step and cut",
          "[interop][vulkan]") {
    Scene s;
    if (!s.why.empty()) return skipped(s.why);
    Vk vk;
    if (!vk.why.empty()) return skipped("Vulkan: " + vk.why);

    const uint32_t V0 = vertex_count(s.cloth);
    Layout a;  // the vertex buffer starts 256 bytes into the memory, as a suballocation would
    a.offset = 256;
    a.capacity = V0 + 256;
    const VkDeviceSize bytes = a.offset + VkDeviceSize(a.capacity) * 24 + 64;
    Vk::Buffer buf = vk.buffer(bytes, true);
    vk.fill(buf, bytes);
    tc_render_target_desc d = target_desc(TC_RENDER_TARGET_OPAQUE_FD, a);
    d.memory_size = buf.allocation;
    d.memory_fd = vk.export_fd(buf);
    uint32_t id = 0;
    TC_REQUIRE_OK(tc_cloth_add_render_target(s.cloth, &d, &id));  // the descriptor is the library's now
    check_bytes(vk.read(buf, bytes), expected_bytes(s.cloth, a, bytes), "written on adding");
    for (int k = 0; k < 5; ++k) {
        step(s.cloth, 1);
        check_bytes(vk.read(buf, bytes), expected_bytes(s.cloth, a, bytes), "after a step");
    }
    s.cut_across();
    check_bytes(vk.read(buf, bytes), expected_bytes(s.cloth, a, bytes), "after the cut");
    step(s.cloth, 3);
    check_bytes(vk.read(buf, bytes), expected_bytes(s.cloth, a, bytes), "after more steps");

    // the same memory imported a second time, positions alone: two targets on one allocation
    Layout b;
    b.offset = 0;
    b.capacity = 8;
    b.stride = 12;
    b.nrm = TC_RENDER_NO_ATTRIBUTE;
    tc_render_target_desc d2 = target_desc(TC_RENDER_TARGET_OPAQUE_FD, b);
    d2.memory_size = buf.allocation;
    d2.memory_fd = vk.export_fd(buf);
    uint32_t id2 = 0;
    TC_REQUIRE_OK(tc_cloth_add_render_target(s.cloth, &d2, &id2));
    step(s.cloth, 1);
    std::vector<unsigned char> want = expected_bytes(s.cloth, a, bytes);
    const std::vector<float> x = positions(s.cloth);
    std::memcpy(want.data(), x.data(), 8 * 12);  // b's 96 bytes lie before a's 256
    check_bytes(vk.read(buf, bytes), want, "two targets in one allocation");

    TC_REQUIRE_OK(tc_cloth_remove_render_target(s.cloth, id));
    TC_REQUIRE_OK(tc_cloth_remove_render_target(s.cloth, id2));
    const std::vector<unsigned char> last = vk.read(buf, bytes);
    step(s.cloth, 2);
    check_bytes(vk.read(buf, bytes), last, "removed targets are not written");
    vk.destroy(buf);
}

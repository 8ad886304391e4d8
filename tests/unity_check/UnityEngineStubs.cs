// UnityEngineStubs.cs - the UnityEngine members that bindings/unity's scripts
// (and tests/unity_check/SmokeTest.cs) use, with the signatures of Unity
// 2021.3's API, so that those scripts compile without Unity (check.sh).
//
// The bodies do just enough of what Unity does for the smoke test to run the
// behaviour: AddComponent runs Awake (at once on an active GameObject, on
// activation otherwise) and honours RequireComponent, Destroy runs OnDestroy,
// SendMessage calls a method by name, and Mesh refuses what Unity refuses
// (normals or uvs whose count is not the vertex count, vertices fewer than the
// triangles reference, indices past the 16-bit format). Transforms are
// translation and scale only. Nothing here is meant to stand in for Unity
// beyond that.
using System;
using System.Collections.Generic;
using System.Reflection;
using UnityEngine.Rendering;

namespace UnityEngine.Rendering
{
    public enum IndexFormat
    {
        UInt16 = 0,
        UInt32 = 1,
    }

    [Flags]
    public enum MeshUpdateFlags
    {
        Default = 0,
        DontValidateIndices = 1,
        DontResetBoneBounds = 2,
        DontNotifyMeshUsers = 4,
        DontRecalculateBounds = 8,
    }
}

namespace UnityEngine
{
    // ------------------------------------------------------------ attributes

    [AttributeUsage(AttributeTargets.Field, Inherited = true, AllowMultiple = false)]
    public abstract class PropertyAttribute : Attribute
    {
    }

    [AttributeUsage(AttributeTargets.Field, Inherited = true, AllowMultiple = false)]
    public sealed class SerializeField : Attribute
    {
    }

    [AttributeUsage(AttributeTargets.Field, Inherited = true, AllowMultiple = true)]
    public class HeaderAttribute : PropertyAttribute
    {
        public readonly string header;
        public HeaderAttribute(string header) { this.header = header; }
    }

    [AttributeUsage(AttributeTargets.Field, Inherited = true, AllowMultiple = false)]
    public class TooltipAttribute : PropertyAttribute
    {
        public readonly string tooltip;
        public TooltipAttribute(string tooltip) { this.tooltip = tooltip; }
    }

    [AttributeUsage(AttributeTargets.Field, Inherited = true, AllowMultiple = false)]
    public sealed class MinAttribute : PropertyAttribute
    {
        public readonly float min;
        public MinAttribute(float min) { this.min = min; }
    }

    [AttributeUsage(AttributeTargets.Class, AllowMultiple = true, Inherited = true)]
    public sealed class RequireComponent : Attribute
    {
        public Type m_Type0;
        public Type m_Type1;
        public Type m_Type2;
        public RequireComponent(Type requiredComponent) { m_Type0 = requiredComponent; }
        public RequireComponent(Type requiredComponent, Type requiredComponent2)
        {
            m_Type0 = requiredComponent;
            m_Type1 = requiredComponent2;
        }
    }

    [AttributeUsage(AttributeTargets.Class, Inherited = false, AllowMultiple = false)]
    public sealed class DisallowMultipleComponent : Attribute
    {
    }

    [AttributeUsage(AttributeTargets.Class, Inherited = false, AllowMultiple = false)]
    public sealed class AddComponentMenu : Attribute
    {
        public AddComponentMenu(string menuName) { componentMenu = menuName; }
        public string componentMenu { get; private set; }
    }

    // ----------------------------------------------------------------- maths

    public struct Vector2 : IEquatable<Vector2>
    {
        public float x;
        public float y;

        public Vector2(float x, float y)
        {
            this.x = x;
            this.y = y;
        }

        public static implicit operator Vector2(Vector3 v) { return new Vector2(v.x, v.y); }

        // Unity compares within 1e-5 in length, not exactly.
        public static bool operator ==(Vector2 lhs, Vector2 rhs)
        {
            float dx = lhs.x - rhs.x, dy = lhs.y - rhs.y;
            return dx * dx + dy * dy < 9.99999944E-11f;
        }

        public static bool operator !=(Vector2 lhs, Vector2 rhs) { return !(lhs == rhs); }

        public bool Equals(Vector2 other) { return x == other.x && y == other.y; }
        public override bool Equals(object other) { return other is Vector2 && Equals((Vector2)other); }
        public override int GetHashCode() { return x.GetHashCode() ^ (y.GetHashCode() << 2); }
    }

    public struct Vector3 : IEquatable<Vector3>
    {
        public float x;
        public float y;
        public float z;

        public Vector3(float x, float y, float z)
        {
            this.x = x;
            this.y = y;
            this.z = z;
        }

        public static Vector3 operator +(Vector3 a, Vector3 b) { return new Vector3(a.x + b.x, a.y + b.y, a.z + b.z); }
        public static Vector3 operator -(Vector3 a, Vector3 b) { return new Vector3(a.x - b.x, a.y - b.y, a.z - b.z); }

        public bool Equals(Vector3 other) { return x == other.x && y == other.y && z == other.z; }
        public override bool Equals(object other) { return other is Vector3 && Equals((Vector3)other); }
        public override int GetHashCode() { return x.GetHashCode() ^ (y.GetHashCode() << 2) ^ (z.GetHashCode() >> 2); }
        public override string ToString() { return "(" + x + ", " + y + ", " + z + ")"; }
    }

    /// <summary>Column vectors (v' = M v); the fields are declared column by column, as in Unity.</summary>
    public struct Matrix4x4
    {
        public float m00, m10, m20, m30;
        public float m01, m11, m21, m31;
        public float m02, m12, m22, m32;
        public float m03, m13, m23, m33;

        public float this[int row, int column]
        {
            get { return this[row + column * 4]; }
            set { this[row + column * 4] = value; }
        }

        public float this[int index]
        {
            get
            {
                switch (index)
                {
                    case 0: return m00; case 1: return m10; case 2: return m20; case 3: return m30;
                    case 4: return m01; case 5: return m11; case 6: return m21; case 7: return m31;
                    case 8: return m02; case 9: return m12; case 10: return m22; case 11: return m32;
                    case 12: return m03; case 13: return m13; case 14: return m23; case 15: return m33;
                    default: throw new IndexOutOfRangeException("Invalid matrix index!");
                }
            }
            set
            {
                switch (index)
                {
                    case 0: m00 = value; break; case 1: m10 = value; break; case 2: m20 = value; break; case 3: m30 = value; break;
                    case 4: m01 = value; break; case 5: m11 = value; break; case 6: m21 = value; break; case 7: m31 = value; break;
                    case 8: m02 = value; break; case 9: m12 = value; break; case 10: m22 = value; break; case 11: m32 = value; break;
                    case 12: m03 = value; break; case 13: m13 = value; break; case 14: m23 = value; break; case 15: m33 = value; break;
                    default: throw new IndexOutOfRangeException("Invalid matrix index!");
                }
            }
        }

        public static Matrix4x4 identity
        {
            get
            {
                var m = new Matrix4x4();
                m.m00 = m.m11 = m.m22 = m.m33 = 1f;
                return m;
            }
        }

        public static Matrix4x4 operator *(Matrix4x4 lhs, Matrix4x4 rhs)
        {
            var r = new Matrix4x4();
            for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j)
                {
                    float s = 0f;
                    for (int k = 0; k < 4; ++k) s += lhs[i, k] * rhs[k, j];
                    r[i, j] = s;
                }
            return r;
        }

        /// <summary>OpenGL-convention perspective projection; fov is vertical, in degrees.</summary>
        public static Matrix4x4 Perspective(float fov, float aspect, float zNear, float zFar)
        {
            float f = 1f / (float)Math.Tan(fov * Math.PI / 360.0);
            var m = new Matrix4x4();
            m.m00 = f / aspect;
            m.m11 = f;
            m.m22 = (zFar + zNear) / (zNear - zFar);
            m.m23 = 2f * zFar * zNear / (zNear - zFar);
            m.m32 = -1f;
            return m;
        }
    }

    public struct Rect
    {
        private float m_XMin, m_YMin, m_Width, m_Height;

        public Rect(float x, float y, float width, float height)
        {
            m_XMin = x;
            m_YMin = y;
            m_Width = width;
            m_Height = height;
        }

        public float x { get { return m_XMin; } set { m_XMin = value; } }
        public float y { get { return m_YMin; } set { m_YMin = value; } }
        public float width { get { return m_Width; } set { m_Width = value; } }
        public float height { get { return m_Height; } set { m_Height = value; } }
    }

    // --------------------------------------------------------------- objects

    public class Object
    {
        internal bool m_Destroyed;

        public string name { get; set; }

        public static void Destroy(Object obj)
        {
            if (obj != null && !obj.m_Destroyed) obj.DestroyNow();
        }

        internal virtual void DestroyNow() { m_Destroyed = true; }
    }

    public class Component : Object
    {
        internal GameObject m_GameObject;
        internal bool m_Awoken;

        public GameObject gameObject { get { return m_GameObject; } }
        public Transform transform { get { return m_GameObject.transform; } }

        public T GetComponent<T>() { return m_GameObject.GetComponent<T>(); }

        public void SendMessage(string methodName)
        {
            MethodInfo m = GetType().GetMethod(methodName, BindingFlags.Instance | BindingFlags.Public |
                                                           BindingFlags.NonPublic, null, Type.EmptyTypes, null);
            if (m == null) throw new MissingMethodException(GetType().Name, methodName);
            m.Invoke(this, null);
        }

        internal void Invoke(string methodName)
        {
            MethodInfo m = GetType().GetMethod(methodName, BindingFlags.Instance | BindingFlags.Public |
                                                           BindingFlags.NonPublic, null, Type.EmptyTypes, null);
            if (m != null) m.Invoke(this, null);
        }
    }

    public class Behaviour : Component
    {
        private bool m_Enabled = true;

        public bool enabled { get { return m_Enabled; } set { m_Enabled = value; } }
        // Unity's also asks the parents; the smoke test never nests inactive ones.
        public bool isActiveAndEnabled { get { return m_Enabled && gameObject.activeSelf; } }
    }

    public class MonoBehaviour : Behaviour
    {
    }

    public sealed class GameObject : Object
    {
        private readonly List<Component> m_Components = new List<Component>();
        private readonly Transform m_Transform;
        private bool m_Active = true;

        public GameObject(string name)
        {
            this.name = name;
            m_Transform = new Transform();
            m_Transform.m_GameObject = this;
            m_Components.Add(m_Transform);
        }

        public Transform transform { get { return m_Transform; } }
        public int layer { get; set; }
        public bool activeSelf { get { return m_Active; } }

        public void SetActive(bool value)
        {
            m_Active = value;
            if (value) AwakeAll();
        }

        public T AddComponent<T>() where T : Component
        {
            return (T)AddComponent(typeof(T));
        }

        private Component AddComponent(Type type)
        {
            foreach (RequireComponent r in type.GetCustomAttributes(typeof(RequireComponent), true))
                foreach (Type t in new[] { r.m_Type0, r.m_Type1, r.m_Type2 })
                    if (t != null && Find(t) == null) AddComponent(t);
            var c = (Component)Activator.CreateInstance(type, true);
            c.m_GameObject = this;
            c.name = name;
            m_Components.Add(c);
            if (m_Active) AwakeAll();
            return c;
        }

        public T GetComponent<T>()
        {
            object c = Find(typeof(T));
            return c == null ? default(T) : (T)c;
        }

        private Component Find(Type type)
        {
            foreach (Component c in m_Components)
                if (type.IsInstanceOfType(c)) return c;
            return null;
        }

        private void AwakeAll()
        {
            foreach (Component c in m_Components.ToArray())
            {
                if (c.m_Awoken) continue;
                c.m_Awoken = true;
                c.Invoke("Awake");
            }
        }

        internal override void DestroyNow()
        {
            base.DestroyNow();
            foreach (Transform child in m_Transform.m_Children.ToArray()) Destroy(child.gameObject);
            foreach (Component c in m_Components)
            {
                if (c.m_Awoken) c.Invoke("OnDestroy");
                c.m_Destroyed = true;
            }
        }
    }

    public sealed class Transform : Component
    {
        internal readonly List<Transform> m_Children = new List<Transform>();
        private Transform m_Parent;

        internal Transform() { }

        public Vector3 localPosition { get; set; }
        public Vector3 localScale { get; set; } = new Vector3(1f, 1f, 1f);
        public Transform parent { get { return m_Parent; } }

        public void SetParent(Transform parent, bool worldPositionStays)
        {
            if (m_Parent != null) m_Parent.m_Children.Remove(this);
            m_Parent = parent;
            if (parent != null) parent.m_Children.Add(this);
        }

        public Matrix4x4 localToWorldMatrix
        {
            get
            {
                Matrix4x4 m = Matrix4x4.identity;
                m.m00 = localScale.x;
                m.m11 = localScale.y;
                m.m22 = localScale.z;
                m.m03 = localPosition.x;
                m.m13 = localPosition.y;
                m.m23 = localPosition.z;
                return m_Parent == null ? m : m_Parent.localToWorldMatrix * m;
            }
        }

        public Vector3 InverseTransformPoint(Vector3 position)
        {
            Matrix4x4 m = localToWorldMatrix;
            return new Vector3((position.x - m.m03) / m.m00, (position.y - m.m13) / m.m11, (position.z - m.m23) / m.m22);
        }

        public Vector3 InverseTransformVector(Vector3 vector)
        {
            Matrix4x4 m = localToWorldMatrix;
            return new Vector3(vector.x / m.m00, vector.y / m.m11, vector.z / m.m22);
        }
    }

    // ------------------------------------------------------------- rendering

    public class Material : Object
    {
    }

    public sealed class Mesh : Object
    {
        private Vector3[] m_Vertices = new Vector3[0];
        private Vector3[] m_Normals = new Vector3[0];
        private Vector2[] m_Uv = new Vector2[0];
        private int[] m_Triangles = new int[0];
        private int m_MaxIndex = -1;

        public Mesh() { }

        public IndexFormat indexFormat { get; set; }
        public int vertexCount { get { return m_Vertices.Length; } }
        public bool isReadable { get { return true; } }
        internal bool destroyed { get { return m_Destroyed; } }

        public Vector3[] vertices
        {
            get { return (Vector3[])m_Vertices.Clone(); }
            set { SetVertices(value, 0, value.Length); }
        }

        public Vector3[] normals
        {
            get { return (Vector3[])m_Normals.Clone(); }
            set { SetNormals(value, 0, value.Length); }
        }

        public Vector2[] uv
        {
            get { return (Vector2[])m_Uv.Clone(); }
            set { SetUVs(0, value, 0, value.Length); }
        }

        public int[] triangles
        {
            get { return (int[])m_Triangles.Clone(); }
            set { SetTriangles(value, 0, value.Length, 0); }
        }

        public void MarkDynamic() { }

        public void Clear(bool keepVertexLayout = true)
        {
            m_Vertices = new Vector3[0];
            m_Normals = new Vector3[0];
            m_Uv = new Vector2[0];
            m_Triangles = new int[0];
            m_MaxIndex = -1;
        }

        public void SetVertices(Vector3[] inVertices, int start, int length, MeshUpdateFlags flags = MeshUpdateFlags.Default)
        {
            if (length <= m_MaxIndex)
                throw new InvalidOperationException("Mesh.vertices is too small. The supplied vertex array has less " +
                                                    "vertices than are referenced by the triangles array.");
            Copy(ref m_Vertices, inVertices, start, length);
        }

        public void SetNormals(Vector3[] inNormals, int start, int length, MeshUpdateFlags flags = MeshUpdateFlags.Default)
        {
            if (length != m_Vertices.Length)
                throw new InvalidOperationException("Mesh.normals is out of bounds. The supplied array needs to be the same size as the Mesh.vertices array.");
            Copy(ref m_Normals, inNormals, start, length);
        }

        public void SetUVs(int channel, Vector2[] uvs, int start, int length, MeshUpdateFlags flags = MeshUpdateFlags.Default)
        {
            if (channel != 0) throw new NotSupportedException("stub: uv channel 0 only");
            if (length != m_Vertices.Length)
                throw new InvalidOperationException("Mesh.uv is out of bounds. The supplied array needs to be the same size as the Mesh.vertices array.");
            Copy(ref m_Uv, uvs, start, length);
        }

        public void SetTriangles(int[] triangles, int trianglesStart, int trianglesLength, int submesh,
                                 bool calculateBounds = true, int baseVertex = 0)
        {
            if (submesh != 0) throw new NotSupportedException("stub: submesh 0 only");
            if (trianglesLength % 3 != 0) throw new ArgumentException("Failed setting triangles. The number of supplied triangle indices must be a multiple of 3.");
            int max = -1;
            for (int i = 0; i < trianglesLength; ++i)
            {
                int v = triangles[trianglesStart + i] + baseVertex;
                if (v < 0 || v >= m_Vertices.Length)
                    throw new ArgumentException("Failed setting triangles. Some indices are referencing out of bounds vertices.");
                max = Math.Max(max, v);
            }
            if (indexFormat == IndexFormat.UInt16 && max > 65535)
                throw new ArgumentException("Failed setting triangles: index above 65535 with a 16-bit index format.");
            Copy(ref m_Triangles, triangles, trianglesStart, trianglesLength);
            m_MaxIndex = max;
        }

        public void RecalculateBounds() { }

        // Reuses the stored array when the length is unchanged, as Unity
        // reuses its buffers, so that a steady upload allocates nothing here.
        private static void Copy<T>(ref T[] to, T[] from, int start, int length)
        {
            if (start < 0 || length < 0 || start + length > from.Length) throw new ArgumentOutOfRangeException(nameof(length));
            if (to.Length != length) to = new T[length];
            Array.Copy(from, start, to, 0, length);
        }

        internal override void DestroyNow() { base.DestroyNow(); }
    }

    public sealed class MeshFilter : Component
    {
        public Mesh sharedMesh { get; set; }
    }

    public class Renderer : Component
    {
        private bool m_Enabled = true;

        public bool enabled { get { return m_Enabled; } set { m_Enabled = value; } }
        public Material sharedMaterial { get; set; }
    }

    public sealed class MeshRenderer : Renderer
    {
    }

    public sealed class Camera : Behaviour
    {
        private static readonly List<Camera> s_Cameras = new List<Camera>();

        public Camera() { s_Cameras.Add(this); }

        /// <summary>Unity: the first enabled camera tagged MainCamera; here the first made.</summary>
        public static Camera main { get { return s_Cameras.Count == 0 ? null : s_Cameras[0]; } }

        public Matrix4x4 projectionMatrix { get; set; }
        public Matrix4x4 worldToCameraMatrix { get; set; }
        public Rect pixelRect { get; set; }

        public Vector3 ScreenToViewportPoint(Vector3 position)
        {
            Rect r = pixelRect;
            return new Vector3((position.x - r.x) / r.width, (position.y - r.y) / r.height, position.z);
        }
    }

    // ------------------------------------------------------------- services

    public static partial class Input
    {
        public static bool GetMouseButton(int button) { return StubMouseButtonHeld(button); }
        public static Vector3 mousePosition { get { return StubMousePosition(); } }

        static partial void StubMouseButton(int button, ref bool held);
        static partial void StubMouse(ref Vector3 position);

        private static bool StubMouseButtonHeld(int button)
        {
            bool held = false;
            StubMouseButton(button, ref held);
            return held;
        }

        private static Vector3 StubMousePosition()
        {
            var p = new Vector3();
            StubMouse(ref p);
            return p;
        }
    }

    public static class Time
    {
        public static float fixedDeltaTime { get; set; } = 0.02f;
    }

    public static class Debug
    {
        public static void LogException(Exception exception, Object context)
        {
            Console.Error.WriteLine("LogException (" + (context == null ? "null" : context.name) + "): " + exception);
        }
    }
}

// DragCutSample.cs - cuts a TearClothBehaviour where the mouse is dragged.
//
// Each frame the button is held, the segment from the last mouse position to
// the current one goes to CutScreen. Every segment starts where the previous
// one ended, which is what lets the library run the cut on from its crack tip,
// so a slow drag cuts one continuous line instead of a row of slits.
using UnityEngine;

namespace TearCloth.Samples
{
    [AddComponentMenu("TearCloth/Samples/Drag Cut")]
    public sealed class DragCutSample : MonoBehaviour
    {
        [SerializeField, Tooltip("The cloth to cut.")]
        private TearClothBehaviour cloth;

        [SerializeField, Tooltip("The camera the cloth is seen through; empty: the main camera.")]
        private Camera viewCamera;

        [SerializeField, Tooltip("0 left, 1 right, 2 middle.")]
        private int mouseButton = 0;

        private readonly Vector2[] _segment = new Vector2[2];
        private Vector2 _last;
        private bool _dragging;

        private void Update()
        {
            if (cloth == null || !Input.GetMouseButton(mouseButton))
            {
                _dragging = false;
                return;
            }
            Vector2 mouse = Input.mousePosition;
            if (!_dragging)
            {
                _last = mouse;
                _dragging = true;
                return;
            }
            // A mouse at rest spans no cutting surface; the next move carries on from _last.
            if (mouse == _last) return;
            Camera view = viewCamera != null ? viewCamera : Camera.main;
            if (view == null) return;
            _segment[0] = _last;
            _segment[1] = mouse;
            cloth.CutScreen(view, _segment);
            _last = mouse;
        }
    }
}

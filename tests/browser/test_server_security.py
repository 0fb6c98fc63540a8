"""The test servers are not open to other local users: a random token, XSRF checks on.

Without a token and with XSRF checks off, any local user could run code in the kernels (or, through a
page that posts to 127.0.0.1, any web site open in a local browser) while the tests run.
"""

from __future__ import annotations

import json
import urllib.error
import urllib.request

import pytest

import lab

pytestmark = pytest.mark.browser


class _NoRedirect(urllib.request.HTTPRedirectHandler):
    def redirect_request(self, *args, **kwargs):
        return None  # report the redirect (to the login page) instead of following it


def _status_without_token(url: str) -> tuple[int, str]:
    """HTTP status and Location of an unauthenticated GET (redirects not followed)."""
    opener = urllib.request.build_opener(_NoRedirect)
    try:
        with opener.open(url, timeout=10) as response:
            return response.status, ""
    except urllib.error.HTTPError as exc:
        with exc:  # an HTTPError holds the response (its socket) open until closed
            return exc.code, exc.headers.get("Location", "")


def test_lab_rest_api_needs_the_token(lab_session):
    assert len(lab_session.token) >= 32
    assert _status_without_token(f"{lab_session.url}/api/sessions")[0] == 403
    status, location = _status_without_token(f"{lab_session.url}/lab")
    assert status == 302 and "/login" in location
    bad = lab.Server(lab_session.kind, lab_session.url, lab_session.root, lab_session.log, lab_session.process, "wrong")
    with pytest.raises(urllib.error.HTTPError) as refused:
        bad.request("/api/sessions")
    with refused.value:
        assert refused.value.code == 403
    with lab_session.request("/api/sessions") as response:
        assert response.status == 200 and isinstance(json.load(response), list)


def test_lab_checks_xsrf_on_cookie_authenticated_posts(lab_session, lab_page):
    # A page logged in by the token's cookie: a POST without the XSRF header is refused, the same POST
    # with the _xsrf cookie's value as X-XSRFToken goes through (JupyterLab's own requests do that).
    # (From the Lab page: API responses carry a CSP of default-src 'none', which blocks fetch.)
    if not lab_page.url.startswith(f"{lab_session.url}/lab"):
        lab_page.goto(lab_session.page_url("/lab"), wait_until="domcontentloaded")
    codes = lab_page.evaluate(
        """async () => {
          const post = headers => fetch('/api/contents', {method: 'POST', headers,
              body: JSON.stringify({type: 'notebook'})}).then(r => r.status);
          const xsrf = (document.cookie.match(/_xsrf=([^;]+)/) || [])[1] || '';
          return [await post({'Content-Type': 'application/json'}),
                  await post({'Content-Type': 'application/json', 'X-XSRFToken': decodeURIComponent(xsrf)})];
        }"""
    )
    assert codes[0] == 403
    assert codes[1] == 201


def test_voila_needs_the_token(voila_server):
    # The notebook is not rendered (no kernel started): the server sends the visitor to its login page.
    status, location = _status_without_token(f"{voila_server.url}/voila/render/00_index.ipynb")
    assert status == 302 and "/login" in location
